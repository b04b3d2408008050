#!/usr/bin/env python3
"""Nested choice among kernel settings scored by bench/kernel/pose_cv.sh (pose_cv.txt, eleventh round).

Each candidate is NAME=PREFIX, its held-out fold K's eval-pose CSV being PREFIX.K.csv. For each fold K
the candidate with the lowest all-faces mean MAE over the OTHER folds' CSVs is chosen and fold K is
scored with it; the pooled table of those choices is the nested estimate. Also printed: every
candidate's pooled all-faces mean MAE over all folds (what picks the setting to ship).
usage: bench/kernel/pose_nested.py [--folds 5] NAME=PREFIX ..."""
import argparse
import csv

import numpy as np

import pose_pool


def mean_mae(paths):
    rows = [r for p in paths for r in csv.DictReader(open(p)) if r["found"] == "1"]
    err = np.array([[float(r[k]) for k in ("yaw_err", "pitch_err", "roll_err")] for r in rows])
    return np.abs(err).mean(0).mean()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--folds", type=int, default=5)
    ap.add_argument("candidates", nargs="+")
    a = ap.parse_args()
    cands = dict(c.split("=", 1) for c in a.candidates)
    folds = range(a.folds)
    for name, prefix in cands.items():
        print("%-12s pooled all-faces mean MAE %.3f" % (name, mean_mae(["%s.%d.csv" % (prefix, k) for k in folds])))
    chosen = []
    for k in folds:
        others = {n: mean_mae(["%s.%d.csv" % (p, o) for o in folds if o != k]) for n, p in cands.items()}
        best = min(others, key=others.get)
        print("fold %d: chosen on the other folds %s (%.3f)" % (k, best, others[best]))
        chosen.append("%s.%d.csv" % (cands[best], k))
    print("nested estimate, pooled held-out folds:")
    pose_pool.main(chosen)


if __name__ == "__main__":
    main()
