#!/usr/bin/env python3
"""Synthetic correspondences for bench/coarse_vs_teaser.sh (deterministic per seed).

Source points uniform in a cube of side SIDE; inliers map by a random rigid pose plus noise
uniform in [-NOISE, NOISE] per axis; outliers' targets are uniform in the cube. Writes
OUT.csv (header sx,sy,sz,tx,ty,tz) and OUT.truth.json (pose and inlier indices).
"""
import argparse
import json
import math
import random


def random_rotation(rng):
    q = [rng.gauss(0, 1) for _ in range(4)]
    n = math.sqrt(sum(x * x for x in q))
    w, x, y, z = (c / n for c in q)
    return [[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("n", type=int)
    ap.add_argument("outliers", type=float, help="fraction, e.g. 0.9")
    ap.add_argument("out", help="output path without extension")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--noise", type=float, default=0.01)
    ap.add_argument("--side", type=float, default=5.0)
    a = ap.parse_args()
    rng = random.Random(a.seed)
    R = random_rotation(rng)
    t = [rng.uniform(-a.side, a.side) for _ in range(3)]
    n_out = round(a.outliers * a.n)
    is_out = [True] * n_out + [False] * (a.n - n_out)
    rng.shuffle(is_out)
    h = a.side / 2
    rows, inliers = [], []
    for i in range(a.n):
        s = [rng.uniform(-h, h) for _ in range(3)]
        if is_out[i]:
            d = [rng.uniform(-h, h) + t[k] for k in range(3)]
        else:
            d = [sum(R[k][j] * s[j] for j in range(3)) + t[k] + rng.uniform(-a.noise, a.noise) for k in range(3)]
            inliers.append(i)
        rows.append(s + d)
    with open(a.out + ".csv", "w") as f:
        f.write("sx,sy,sz,tx,ty,tz\n")
        for r in rows:
            f.write(",".join("%.9f" % v for v in r) + "\n")
    T = [R[0] + [t[0]], R[1] + [t[1]], R[2] + [t[2]], [0, 0, 0, 1]]
    with open(a.out + ".truth.json", "w") as f:
        json.dump({"T_target_source": T, "inliers": inliers, "noise": a.noise, "side": a.side}, f)


if __name__ == "__main__":
    main()
