#!/usr/bin/env python3
"""Independent check of `shlab sh --format json`: a plain weighted sum over the
pixels in numpy, with the probe-frame convention of docs/conventions.md (row i, col j of
an HxW equirect map: theta = pi(i+0.5)/H, phi = 2pi(j+0.5)/W, direction
(sin t cos p, sin t sin p, cos t), weight = exact cell solid angle), and real
SH up to order 8 from the closed-form Cartesian polynomials of sympy-free
hand-written formulas for l <= 2 plus scipy-free associated Legendre via the
textbook (factorial) normalisation, independent of the Rust recurrence.

Usage: check_sh_numpy.py PROBE.exr SHLAB_JSON  (needs numpy, OpenEXR)
Negative and non-finite pixels are set to 0 first (SH Lab's stated policy).
"""
import json, math, sys
import numpy as np
import OpenEXR

def load(path):
    with OpenEXR.File(path) as f:
        ch = f.channels()
        if "RGB" in ch:
            px = np.asarray(ch["RGB"].pixels, dtype=np.float64)
        else:
            px = np.stack([np.asarray(ch[c].pixels, dtype=np.float64) for c in "RGB"], axis=-1)
    px[~np.isfinite(px).all(axis=-1)] = 0.0
    return np.maximum(px, 0.0)

def assoc_legendre(l, m, x):
    # Textbook P_l^m without Condon-Shortley phase, by the upward recurrence in l.
    pmm = np.ones_like(x)
    s = np.sqrt(1 - x * x)
    for i in range(1, m + 1):
        pmm = pmm * (2 * i - 1) * s
    if l == m:
        return pmm
    pm1 = x * (2 * m + 1) * pmm
    if l == m + 1:
        return pm1
    for ll in range(m + 2, l + 1):
        pll = ((2 * ll - 1) * x * pm1 - (ll + m - 1) * pmm) / (ll - m)
        pmm, pm1 = pm1, pll
    return pm1

def real_sh(l, m, theta, phi):
    am = abs(m)
    k = math.sqrt((2 * l + 1) / (4 * math.pi) * math.factorial(l - am) / math.factorial(l + am))
    p = assoc_legendre(l, am, np.cos(theta))
    if m == 0:
        return k * p
    if m > 0:
        return math.sqrt(2) * k * p * np.cos(am * phi)
    return math.sqrt(2) * k * p * np.sin(am * phi)

def main():
    px = load(sys.argv[1])
    out = json.load(open(sys.argv[2]))
    h, w, _ = px.shape
    i = np.arange(h)
    t0, t1 = np.pi * i / h, np.pi * (i + 1) / h
    theta = np.pi * (i + 0.5) / h
    phi = 2 * np.pi * (np.arange(w) + 0.5) / w
    dw = (np.cos(t0) - np.cos(t1)) * 2 * np.pi / w
    T, P = np.meshgrid(theta, phi, indexing="ij")
    W = np.repeat(dw[:, None], w, axis=1)
    order = out["order"]
    got = np.asarray(out["coefficients"])
    worst = 0.0
    scale = np.abs(got).max()
    for l in range(order + 1):
        for m in range(-l, l + 1):
            y = real_sh(l, m, T, P) * W
            c = np.einsum("ij,ijc->c", y, px)
            k = l * (l + 1) + m
            worst = max(worst, np.abs(c - got[k]).max() / scale)
    print(f"{sys.argv[1]}: order {order}, max |numpy - shlab| / max|L| = {worst:.2e}")
    sys.exit(0 if worst < 1e-6 else 1)

main()
