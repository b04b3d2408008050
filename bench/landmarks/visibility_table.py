#!/usr/bin/env python3
"""Which landmarks the face hides from itself, by yaw: the table of src/landmarks/visibility.cpp.

usage: bench/landmarks/visibility_table.py [--data DIR]

On the AFLW2000 dev faces (--data, default ../shared/data/aflw2000/dev) compares each point's
place on the fitted 3D face (labels.csv x,y: points on the hidden side included) with the
hand-annotated 2D point (NAME.pts: placed on what is seen, e.g. the jaw on the silhouette).
Faces are turned so the nose points to the image left (points re-indexed by the 68-point
mirror map otherwise) and binned by |yaw| (0-15, 15-30, ..., 75-99). A point counts as hidden
from the first bin on where the median distance, over sqrt(w*h) of the hand points' box, is at
least 0.045 and 1.5 times its value in the 0-15 bin, in that bin and every one after it. Prints
the lower edge of that bin per point (99 = never) in the canonical view.
"""
import argparse
import csv
from pathlib import Path

import numpy as np

MIRROR = (list(range(16, -1, -1)) + list(range(26, 16, -1)) + [27, 28, 29, 30] + [35, 34, 33, 32, 31]
          + [45, 44, 43, 42, 47, 46, 39, 38, 37, 36, 41, 40]
          + [54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55] + [64, 63, 62, 61, 60, 67, 66, 65])
BINS = [(0, 15), (15, 30), (30, 45), (45, 60), (60, 75), (75, 99)]


def read_pts(path):
    lines = Path(path).read_text().split("\n")
    start = lines.index("{") + 1
    return np.asarray([[float(v) for v in line.split()[:2]] for line in lines[start:start + 68]]) - 1.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--data", default=str(Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "aflw2000" / "dev"))
    data = Path(ap.parse_args().data)
    per_bin = [[] for _ in BINS]
    with open(data / "labels.csv") as f:
        for row in csv.DictReader(f):
            angles = [float(row[k]) for k in ("yaw_deg", "pitch_deg", "roll_deg")]
            if any(abs(a) > 99 for a in angles):
                continue
            fitted = np.asarray([[float(row[f"x{i}"]), float(row[f"y{i}"])] for i in range(68)])
            hand = read_pts(data / f"{row['name']}.pts")
            w, h = hand.max(0) - hand.min(0)
            d = np.linalg.norm(fitted - hand, axis=1) / np.sqrt(w * h)
            if angles[0] < 0:
                d = d[MIRROR]
            for b, (lo, hi) in enumerate(BINS):
                if lo <= abs(angles[0]) < hi:
                    per_bin[b].append(d)
    med = np.array([np.median(np.array(b), axis=0) for b in per_bin])
    hidden = (med >= 0.045) & (med >= 1.5 * med[0])
    edge = []
    for i in range(68):
        first = 99
        for b in range(len(BINS) - 1, -1, -1):
            if not hidden[b, i]:
                break
            first = BINS[b][0]
        edge.append(first)
    print("faces per bin:", [len(b) for b in per_bin])
    print("hidden from |yaw| (deg), nose to the image left, points 0-67:")
    print(", ".join(str(e) for e in edge))


if __name__ == "__main__":
    main()
