#!/usr/bin/env python3
"""Pools eval-pose --out CSVs (e.g. the held-out folds of bench/kernel/pose_cv.sh)
and prints eval-pose's table over all of them.
usage: bench/kernel/pose_pool.py FOLD0.csv FOLD1.csv ..."""
import csv
import sys

import numpy as np


def main(paths):
    rows = [r for p in paths for r in csv.DictReader(open(p))]
    truth = np.array([[float(r[k]) for k in ("yaw_true", "pitch_true", "roll_true")] for r in rows])
    err = np.array([[float(r[k]) for k in ("yaw_err", "pitch_err", "roll_err")] for r in rows])
    geo = np.array([float(r["geodesic_deg"]) for r in rows])
    found = np.array([r["found"] == "1" for r in rows])
    yaw = np.abs(truth[:, 0])
    bins = [("[0,30]", yaw <= 30), ("(30,60]", (yaw > 30) & (yaw <= 60)), ("(60,99]", yaw > 60),
            ("all", np.ones(len(rows), bool))]
    print("|yaw| bin faces found  share   MAE yaw   pitch    roll    mean    bias yaw   pitch    roll   geodesic")
    for name, sel in bins:
        f = sel & found
        n = max(f.sum(), 1)
        mae = np.abs(err[f]).sum(0) / n
        bias = err[f].sum(0) / n
        print("%-9s %5d %5d %6.1f%%  %7.2f %7.2f %7.2f %7.2f   %+7.2f %+7.2f %+7.2f   %7.2f" % (
            name, sel.sum(), f.sum(), 100.0 * f.sum() / max(sel.sum(), 1), *mae, mae.mean(), *bias,
            geo[f].sum() / n))


if __name__ == "__main__":
    main(sys.argv[1:])
