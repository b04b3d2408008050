#!/usr/bin/env python3
"""Found share and NME by |yaw| bin on AFLW2000-3D faces (the shared dev half).

usage: bench/landmarks/aflw_yaw.py PRED_DIR [PRED_DIR ...] [--data DIR] [--folds K --fold J]
                                    [--match D] [--regions] [--views CSV,... --sweep T,...]

PRED_DIR holds NAME.pts predictions (300-W format, 1-based), e.g. written by
`facetrack landmarks --out PRED_DIR ../shared/data/aflw2000/dev`; a face without a
file is a miss. Ground truth: the hand-annotated NAME.pts of --data (default
../shared/data/aflw2000/dev), the error of each face is the mean point-to-point
distance over the 68 points divided by sqrt(w*h) of the ground-truth points'
bounding box (the usual AFLW2000 protocol). Faces are binned by |yaw| of
labels.csv into [0,30), [30,60), [60,99]; only faces whose three angles are
within +-99 degrees count. --folds K --fold J keeps the J-th of K folds (face i
of the name-sorted list is in fold i % K), the faces a fold model never trained
on. Several PRED_DIRs print one table each, then their paired difference on
the faces both found.

--match D scores the labelled face rather than the first one found (the
labelled-face protocol, bench/landmarks/turned_heads.txt, eighteenth round):
of NAME.pts and NAME.faceK.pts (`facetrack landmarks --faces N`), the fit whose
points' box centre is nearest the labelled points' box centre is the face's,
if it is within D x sqrt(w*h) of that box; else the face is a miss. Without
it, NAME.pts is the face's fit whatever person it is on (the tracker's face).

--regions adds, per bin, the NME of the jaw (points 1-17), brows, nose, eyes
and mouth separately (each region's mean point error over the same sqrt(w*h)).

--views (the CSVs `facetrack landmarks --views` wrote for the faces of PRED_DIR,
comma-separated) with --sweep T1,T2,...: per bin, the found share and NME if a
fit counted only at confidence >= T (what a stricter confidence test would
give; the first face of each photo, NAME.pts).
"""
import argparse
import csv
import math
import sys
from pathlib import Path

import numpy as np

BINS = [(0.0, 30.0), (30.0, 60.0), (60.0, 99.0)]
REGIONS = {"jaw": range(0, 17), "brows": range(17, 27), "nose": range(27, 36), "eyes": range(36, 48),
           "mouth": range(48, 68)}


def read_pts(path):
    lines = Path(path).read_text().split("\n")
    start = lines.index("{") + 1
    pts = [[float(v) for v in line.split()[:2]] for line in lines[start:start + 68]]
    return np.asarray(pts)


def protocol_yaws(data):
    """Yaw (labels.csv, signed) of each face of the usual protocol: all three angles within +-99."""
    yaw = {}
    with open(data / "labels.csv") as f:
        for row in csv.DictReader(f):
            angles = [float(row[k]) for k in ("yaw_deg", "pitch_deg", "roll_deg")]
            if all(abs(a) <= 99.0 for a in angles):
                yaw[row["name"]] = angles[0]
    return yaw


def read_yaw(data):
    return {name: abs(y) for name, y in protocol_yaws(data).items()}


def fold_names(data, folds, fold):
    names = sorted(p.stem for p in data.glob("*.pts"))
    return [n for i, n in enumerate(names) if folds <= 1 or i % folds == fold]


def training_fold_faces(data, folds, exclude_fold):
    """The faces by name less fold exclude_fold (face i of the name-sorted list is in fold i % folds)."""
    names = sorted(p.stem for p in data.glob("*.pts"))
    return [n for i, n in enumerate(names) if not (folds > 1 and i % folds == exclude_fold)]


def box_centre(pts):
    return 0.5 * (pts.min(0) + pts.max(0))


def readable_fits(pred_dir, name, all_faces):
    """The fits written for one image: NAME.pts, and with all_faces its NAME.faceK.pts too."""
    paths = [pred_dir / f"{name}.pts"]
    if all_faces:
        paths += sorted(pred_dir.glob(f"{name}.face*.pts"))
    fits = []
    for p in paths:
        try:
            fits.append(read_pts(p))
        except (OSError, ValueError, IndexError):
            continue
    return fits


def face_means(point_err):
    """Each face's NME from its point errors (None: a miss)."""
    return {n: (None if e is None else float(e.mean())) for n, e in point_err.items()}


def label_scale(gt):
    """sqrt(w*h) of the labelled points' box: the protocol's normalisation."""
    w, h = gt.max(0) - gt.min(0)
    return math.sqrt(w * h)


def point_errors(pred_dir, data, names, match=None):
    """Each face's 68 point errors over sqrt(w*h) (None: a miss); with `match`, of the fit matched to
    the labelled face."""
    out = {}
    for n in names:
        gt = read_pts(data / f"{n}.pts")
        scale = label_scale(gt)
        fits = readable_fits(pred_dir, n, match is not None)
        if match is not None:
            off = [np.linalg.norm(box_centre(f) - box_centre(gt)) / scale for f in fits]
            fits = [fits[int(np.argmin(off))]] if off and min(off) < match else []
        out[n] = np.linalg.norm(fits[0] - gt, axis=1) / scale if fits else None
    return out


def read_confidences(view_files):
    conf = {}
    for path in view_files.split(","):
        with open(path) as f:
            for row in csv.DictReader(f):
                conf[row["name"]] = float(row["confidence"])
    return conf


def sweep_table(err, yaw, conf, thresholds):
    print("| confidence >= | " + " | ".join(f"{lo:.0f}-{hi:.0f} found, NME" for lo, hi in BINS) + " |")
    print("|---|" + "---|" * len(BINS))
    for t in thresholds:
        cells = []
        for lo, hi in BINS:
            names = [n for n in err if lo <= yaw[n] < hi or (hi == BINS[-1][1] and yaw[n] == hi)]
            kept = [err[n] for n in names if err[n] is not None and conf.get(n, -1.0) >= t]
            mean = 100.0 * np.mean(kept) if kept else float("nan")
            cells.append(f"{100.0 * len(kept) / max(1, len(names)):.1f}%, {mean:.2f}%")
        print(f"| {t:g} | " + " | ".join(cells) + " |")


def region_table(point_err, yaw):
    print("| |yaw| | " + " | ".join(REGIONS) + " |")
    print("|---|" + "---|" * len(REGIONS))
    for lo, hi in BINS:
        found = [e for n, e in point_err.items()
                 if e is not None and (lo <= yaw[n] < hi or (hi == BINS[-1][1] and yaw[n] == hi))]
        cells = [f"{100.0 * np.mean([e[list(r)].mean() for e in found]):.2f}%" if found else "nan" for r in REGIONS.values()]
        print(f"| {lo:.0f}-{hi:.0f} | " + " | ".join(cells) + " |")


def table(label, err, yaw):
    print(f"# {label}")
    print("| |yaw| | faces | found | NME (found) | median |")
    print("|---|---|---|---|---|")
    for lo, hi in BINS:
        names = [n for n in err if lo <= yaw[n] < hi or (hi == BINS[-1][1] and yaw[n] == hi)]
        found = [err[n] for n in names if err[n] is not None]
        share = 100.0 * len(found) / max(1, len(names))
        mean = 100.0 * np.mean(found) if found else float("nan")
        med = 100.0 * np.median(found) if found else float("nan")
        print(f"| {lo:.0f}-{hi:.0f} | {len(names)} | {share:.1f}% | {mean:.2f}% | {med:.2f}% |")
    found = [e for e in err.values() if e is not None]
    print(f"| all | {len(err)} | {100.0 * len(found) / max(1, len(err)):.1f}% | "
          f"{100.0 * np.mean(found) if found else float('nan'):.2f}% | "
          f"{100.0 * np.median(found) if found else float('nan'):.2f}% |")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("pred", nargs="+")
    ap.add_argument("--data", default=str(Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "aflw2000" / "dev"))
    ap.add_argument("--folds", type=int, default=1)
    ap.add_argument("--fold", type=int, default=0)
    ap.add_argument("--match", type=float, default=None,
                    help="score the fit matched to the labelled face (centre within D x its size)")
    ap.add_argument("--regions", action="store_true", help="also the NME of each face region by bin")
    ap.add_argument("--views", help="landmarks --views CSVs of the predictions, comma-separated (with --sweep)")
    ap.add_argument("--sweep", help="confidence thresholds, comma-separated: found and NME at each")
    args = ap.parse_args()
    if bool(args.views) != bool(args.sweep):
        sys.exit("--views and --sweep go together")
    data = Path(args.data)
    if not (data / "labels.csv").exists():
        sys.exit(f"{data}: no labels.csv (AFLW2000 dev folder expected)")
    yaw = read_yaw(data)
    names = [n for n in fold_names(data, args.folds, args.fold) if n in yaw]
    all_err = []
    for p in args.pred:
        point_err = point_errors(Path(p), data, names, args.match)
        err = face_means(point_err)
        all_err.append(err)
        table(f"{p} (fold {args.fold} of {args.folds})" if args.folds > 1 else p, err, yaw)
        if args.regions:
            region_table(point_err, yaw)
        if args.sweep:
            sweep_table(err, yaw, read_confidences(args.views), [float(t) for t in args.sweep.split(",")])
    if len(all_err) > 1:
        a, b = all_err[0], all_err[-1]
        for lo, hi in BINS:
            both = [n for n in names if a[n] is not None and b[n] is not None and lo <= yaw[n] <= hi]
            if both:
                d = 100.0 * np.array([b[n] - a[n] for n in both])
                print(f"paired {lo:.0f}-{hi:.0f}: {len(both)} faces, last - first {d.mean():+.2f} +- "
                      f"{d.std(ddof=1) / math.sqrt(len(both)) if len(both) > 1 else 0:.2f} points")


if __name__ == "__main__":
    main()
