#!/usr/bin/env python3
"""Fits the oracle detector (sim_host/include/sim/detection.hpp, OracleParams) to measured CNN
results on rendered frames.

Input: one or more `detector_samples.csv` files written by `scout-sim run --detector cnn
--model M.bin` (one row per ground-truth object per processed frame: its visible box height in
pixels, horizontal distance, motion blur, visible fraction, and whether a CNN detection over the
score threshold matched it with IoU >= 0.5). Output: the logistic model
    p = 1 / (1 + exp(-(bias + size_gain ln h + dist_gain d + blur_gain b + visible_gain v)))
fitted by maximum likelihood (Newton's method, a small ridge term for separable data), and the
false positives per frame (`fp_per_frame`: the flights' `false_positives` / `frames_processed`
from the summary.json beside each samples file, where there is one), written
as JSON that `scout-sim run --detector oracle --oracle FILE.json` reads, and a calibration table
(predicted vs measured detection rate per decile) on stdout.

  python3 tools/sim/fit_oracle.py out/run*/detector_samples.csv -o models/oracle_ssd_100.json
"""
import argparse
import csv
import json
import math
import os
import sys

FEATURES = ["ln_height_px", "distance_m", "blur_px", "visible"]
NAMES = ["bias", "size_gain", "dist_gain", "blur_gain", "visible_gain"]


def read_samples(paths, min_height):
    xs, ys = [], []
    for path in paths:
        try:
            with open(path, newline="") as f:
                rows = list(csv.DictReader(f))
        except OSError as e:
            sys.exit(f"fit_oracle: cannot read {path}: {e.strerror}")
        for i, r in enumerate(rows):
            try:
                h = float(r["height_px"])
                x = [1.0, math.log(max(h, 1.0)), float(r["distance_m"]), float(r["blur_px"]),
                     float(r["visible"])]
                y = int(r["detected"])
            except (KeyError, ValueError) as e:
                sys.exit(f"fit_oracle: {path}: row {i + 2}: bad or missing field ({e})")
            if h >= min_height:
                xs.append(x)
                ys.append(y)
    return xs, ys


def false_positive_rate(paths):
    """(false positives, frames) summed over the summary.json files beside the samples."""
    fps = frames = 0
    for path in paths:
        summary = os.path.join(os.path.dirname(os.path.abspath(path)), "summary.json")
        if not os.path.exists(summary):
            continue
        try:
            with open(summary) as f:
                s = json.load(f)
            fps += int(s["false_positives"])
            frames += int(s["frames_processed"])
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"fit_oracle: {summary}: no false_positives / frames_processed ({e})")
    return fps, frames


def solve(a, b):
    """Gaussian elimination with partial pivoting on a small dense system."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        if abs(m[c][c]) < 1e-12:
            raise ValueError("singular system")
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n + 1):
                m[r][k] -= f * m[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (m[r][n] - sum(m[r][k] * x[k] for k in range(r + 1, n))) / m[r][r]
    return x


def fit(xs, ys, ridge=1e-3, iters=50):
    n = len(xs[0])
    w = [0.0] * n
    for _ in range(iters):
        grad = [-ridge * wi for wi in w]
        hess = [[(ridge if i == j else 0.0) for j in range(n)] for i in range(n)]
        for x, y in zip(xs, ys):
            z = sum(wi * xi for wi, xi in zip(w, x))
            p = 1.0 / (1.0 + math.exp(-max(-40.0, min(40.0, z))))
            for i in range(n):
                grad[i] += (y - p) * x[i]
                for j in range(n):
                    hess[i][j] += p * (1 - p) * x[i] * x[j]
        step = solve(hess, grad)
        w = [wi + si for wi, si in zip(w, step)]
        if max(abs(s) for s in step) < 1e-8:
            break
    return w


def calibration(xs, ys, w, bins=10):
    preds = sorted(((1.0 / (1.0 + math.exp(-sum(a * b for a, b in zip(w, x)))), y)
                    for x, y in zip(xs, ys)))
    n = len(preds)
    print(f"{'bin':>3} {'n':>6} {'predicted':>9} {'measured':>8}")
    for b in range(bins):
        part = preds[b * n // bins:(b + 1) * n // bins]
        if part:
            print(f"{b:>3} {len(part):>6} {sum(p for p, _ in part) / len(part):>9.3f} "
                  f"{sum(y for _, y in part) / len(part):>8.3f}")


def main():
    ap = argparse.ArgumentParser(description="fit the oracle detector to measured CNN results")
    ap.add_argument("samples", nargs="+", help="detector_samples.csv files")
    ap.add_argument("-o", "--out", required=True, help="oracle parameter JSON to write")
    ap.add_argument("--min-height", type=float, default=6.0, help="ignore boxes below (px)")
    args = ap.parse_args()
    xs, ys = read_samples(args.samples, args.min_height)
    if len(xs) < 20:
        sys.exit(f"fit_oracle: {len(xs)} samples: too few to fit (fly more CNN missions)")
    pos = sum(ys)
    print(f"fit_oracle: {len(xs)} samples, {pos} detected ({100.0 * pos / len(xs):.1f} %)")
    w = fit(xs, ys)
    params = dict(zip(NAMES, w))
    params["min_height_px"] = args.min_height
    fps, frames = false_positive_rate(args.samples)
    if frames:
        params["fp_per_frame"] = fps / frames
    params["samples"] = len(xs)
    params["detected"] = pos
    for k, v in zip(NAMES, w):
        print(f"  {k:<13} {v:+.4f}")
    if frames:
        print(f"  fp_per_frame  {fps / frames:.4f} ({fps} false positives in {frames} frames)")
    calibration(xs, ys, w)
    with open(args.out, "w") as f:
        json.dump(params, f, indent=2)
        f.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
