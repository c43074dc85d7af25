#!/usr/bin/env python3
"""SH Lab's projection against ducc0 on the same 2048x1024 RGB map, one thread.

    pip install ducc0 numpy
    cargo build --release
    python3 benches/ducc0_compare.py [--shlab target/release/shlab] [--size 2048x1024] [--runs 7]

Writes a seeded HDR-like equirect map as a Radiance .hdr (RGBE), decodes
it exactly as SH Lab's decoder does (m * 2^(e-136)), projects it with
ducc0.sht.experimental.adjoint_synthesis_2d (F1 grid, phi0 = pi/W, the
exact row solid angles as ringfactor, float32, nthreads=1) per channel,
and runs `shlab sh FILE --order L --format json` with RAYON_NUM_THREADS=1
(its `seconds` is the projection alone). Prints a Markdown table of the
best of --runs times and the ratio, and the largest difference between
the two sets of coefficients (ducc0's complex alm carry the Condon-Shortley
phase; they are converted to SH Lab's real basis without it).

Not part of the test command: it needs ducc0, which the CI machine lacks.
"""

import argparse
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time

import numpy as np
import ducc0


def seeded_map(width, height):
    """A smooth sky, a bright sun and per-texel noise, like benches/common.rs."""
    rng = np.random.default_rng(12345)
    rows = np.arange(height)[:, None]
    cols = np.arange(width)[None, :]
    sky = 1.0 - rows / height + 0.0 * cols
    sun = np.where((rows * 8 // height == 2) & (cols * 64 // width == 10), 5000.0, 0.0)
    noise = rng.random((height, width))
    r = sky + sun + 0.1 * noise
    g = 0.8 * sky + sun
    b = 0.5 + 0.9 * sun + 0.05 * noise
    return np.stack([r, g, b], axis=-1).astype(np.float64)


def to_rgbe(img):
    """Quantise to RGBE and return (bytes, exactly decoded float32 image)."""
    peak = img.max(axis=-1)
    e = np.where(peak > 1e-32, np.floor(np.log2(np.maximum(peak, 1e-32))) + 1, -128)
    scale = np.ldexp(1.0, (8 - e).astype(np.int64))  # mantissa = value * 2^(8-e) < 256
    m = np.clip(np.floor(img * scale[..., None]), 0, 255).astype(np.uint8)
    ee = np.clip(e + 128, 0, 255).astype(np.uint8)
    ee = np.where(peak > 1e-32, ee, 0).astype(np.uint8)
    rgbe = np.concatenate([m, ee[..., None]], axis=-1)
    decoded = np.where(ee[..., None] == 0, 0.0, m * np.ldexp(1.0, ee[..., None].astype(np.int64) - 136))
    return rgbe, decoded.astype(np.float32)


def write_hdr(path, rgbe):
    height, width, _ = rgbe.shape
    with open(path, "wb") as f:
        f.write(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n")
        f.write(f"-Y {height} +X {width}\n".encode())
        f.write(rgbe.tobytes())  # flat (uncompressed) scanlines


def row_solid_angles(width, height):
    t0 = math.pi * np.arange(height) / height
    t1 = math.pi * (np.arange(height) + 1) / height
    return 2.0 * np.sin(0.5 * (t0 + t1)) * np.sin(0.5 * (t1 - t0)) * 2.0 * math.pi / width


def ducc0_project(img, lmax, runs):
    height, width, _ = img.shape
    ring = row_solid_angles(width, height)
    channels = [np.ascontiguousarray(img[..., ch])[None, :, :] for ch in range(3)]
    best = math.inf
    for _ in range(runs):
        start = time.perf_counter()
        alms = [
            ducc0.sht.experimental.adjoint_synthesis_2d(
                map=c, spin=0, lmax=lmax, geometry="F1", phi0=math.pi / width, ringfactor=ring, nthreads=1
            )[0]
            for c in channels
        ]
        best = min(best, time.perf_counter() - start)
    return best, alms


def ducc0_to_real(alm, lmax):
    """Complex alm (healpy order, Condon-Shortley phase) -> real SH, k = l(l+1)+m."""
    out = np.zeros((lmax + 1) ** 2)
    for m in range(lmax + 1):
        for l in range(m, lmax + 1):
            a = alm[m * (2 * lmax + 1 - m) // 2 + l]
            if m == 0:
                out[l * (l + 1)] = a.real
            else:
                sign = -1.0 if m % 2 else 1.0
                out[l * (l + 1) + m] = math.sqrt(2.0) * sign * a.real
                out[l * (l + 1) - m] = -math.sqrt(2.0) * sign * a.imag
    return out


def shlab_project(shlab, path, order, runs):
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    best, coefficients = math.inf, None
    for _ in range(runs):
        out = subprocess.run(
            [shlab, "sh", path, "--order", str(order), "--format", "json"],
            env=env, check=True, capture_output=True, text=True,
        ).stdout
        data = json.loads(out)
        best = min(best, data["seconds"])
        coefficients = np.array(data["coefficients"], dtype=np.float64)
    return best, coefficients


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--shlab", default="target/release/shlab")
    parser.add_argument("--size", default="2048x1024")
    parser.add_argument("--runs", type=int, default=7)
    parser.add_argument("--orders", default="2,8,16,32")
    args = parser.parse_args()
    width, height = map(int, args.size.split("x"))
    rgbe, img = to_rgbe(seeded_map(width, height))
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, f"seeded-{width}x{height}.hdr")
        write_hdr(path, rgbe)
        print(f"{width}x{height} RGB, one thread, best of {args.runs}; ducc0 {ducc0.__version__}, float32\n")
        print("| L | ducc0 f32 (ms) | shlab `sh` (ms) | ducc0 / shlab | max |Δ| / max |L| |")
        print("|---|---|---|---|---|")
        for order in map(int, args.orders.split(",")):
            t_ducc, alms = ducc0_project(img, order, args.runs)
            t_shlab, coefficients = shlab_project(args.shlab, path, order, args.runs)
            ours = coefficients.reshape(-1, 3)
            theirs = np.stack([ducc0_to_real(a, order) for a in alms], axis=-1)
            diff = np.abs(ours - theirs).max() / np.abs(theirs).max()
            print(f"| {order} | {t_ducc * 1e3:.2f} | {t_shlab * 1e3:.2f} | {t_ducc / t_shlab:.2f} | {diff:.1e} |")
            sys.stdout.flush()


if __name__ == "__main__":
    main()
