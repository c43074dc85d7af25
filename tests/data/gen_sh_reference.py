#!/usr/bin/env python3
"""Generates tests/data/sh_reference.json: real SH values Y_lm in high
precision (mpmath, 50 digits) for the basis test in tests/core/sh/basis.rs.

Convention (SH Lab's, see src/sh.rs): real, orthonormal, no Condon-Shortley
phase, z up. Computed here from the textbook definition with factorials,
independently of the recurrence under test:
  Y_lm = sqrt(2) N_l|m| P_l^|m|(cos t) cos(m p)    (m > 0)
  Y_lm = sqrt(2) N_l|m| P_l^|m|(cos t) sin(|m| p)  (m < 0)
  Y_l0 = N_l0 P_l(cos t),  N_lm = sqrt((2l+1)/(4 pi) (l-m)!/(l+m)!)
where P_l^m(x) = (1-x^2)^(m/2) d^m/dx^m P_l(x) (no (-1)^m phase), from the
explicit sum P_l(x) = 2^-l sum_k (-1)^k C(l,k) C(2l-2k,l) x^(l-2k) in exact
integer coefficients, with sin(theta) taken as sqrt(x^2+y^2)/r.

Each direction is stored as the f64 vector the Rust test passes in; the
angles are recovered from exactly those f64 numbers, so the reference is
the value at the very input the code sees.

Run: python3 tests/data/gen_sh_reference.py  (needs mpmath; ~1 min)
"""
import json
import mpmath as mp

# The explicit Legendre sum cancels heavily at l = 100: work with 200 digits.
mp.mp.dps = 200

# (theta, phi) before rounding to f64 unit vectors: the poles, near-poles
# (1e-8 from each), the equator, and generic directions.
ANGLES = [
    (0.0, 0.0),
    (mp.pi, 0.0),
    (1e-8, 0.7),
    (mp.pi - 1e-8, 2.1),
    (mp.pi / 2, 0.0),
    (0.3, 1.1),
    (1.0, -2.4),
    (2.5, 4.0),
]
FULL_UP_TO = 20
EXTRA_BANDS = [25, 32, 50, 64, 90, 99, 100]


def f64_direction(theta, phi):
    t, p = mp.mpf(theta), mp.mpf(phi)
    return [float(mp.sin(t) * mp.cos(p)), float(mp.sin(t) * mp.sin(p)), float(mp.cos(t))]


def legendre_factor(l, m, ct):
    """d^m/dx^m P_l(x) at x = ct."""
    total = mp.mpf(0)
    for k in range(l // 2 + 1):
        n = l - 2 * k
        if n < m:
            break
        c = (-1) ** k * mp.binomial(l, k) * mp.binomial(2 * l - 2 * k, l)
        total += c * mp.factorial(n) / mp.factorial(n - m) * ct ** (n - m)
    return total / mp.mpf(2) ** l


def real_sh(l, m, x, y, z):
    x, y, z = mp.mpf(x), mp.mpf(y), mp.mpf(z)
    r = mp.sqrt(x * x + y * y + z * z)
    ct = z / r
    st = mp.sqrt(x * x + y * y) / r
    phi = mp.atan2(y, x)
    am = abs(m)
    n = mp.sqrt((2 * l + 1) / (4 * mp.pi) * mp.factorial(l - am) / mp.factorial(l + am))
    p = st ** am * legendre_factor(l, am, ct)
    if m == 0:
        return n * p
    if m > 0:
        return mp.sqrt(2) * n * p * mp.cos(am * phi)
    return mp.sqrt(2) * n * p * mp.sin(am * phi)


def main():
    bands = list(range(FULL_UP_TO + 1)) + EXTRA_BANDS
    out = {"convention": "real, orthonormal, no Condon-Shortley phase, z up, k = l(l+1)+m",
           "digits": 17, "directions": []}
    for theta, phi in ANGLES:
        d = f64_direction(theta, phi)
        values = []
        for l in bands:
            for m in range(-l, l + 1):
                values.append([l, m, float(real_sh(l, m, *d))])
        out["directions"].append({"direction": d, "values": values})
    with open(__file__.replace("gen_sh_reference.py", "sh_reference.json"), "w") as f:
        json.dump(out, f, separators=(",", ":"))


main()
