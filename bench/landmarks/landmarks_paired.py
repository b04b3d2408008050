#!/usr/bin/env python3
"""Paired comparison of landmark predictions on the same faces.

usage: bench/landmarks/landmarks_paired.py [--below X] [--regions] GT_DIR PRED_DIR [PRED_DIR ...]

Every PRED_DIR holds NAME.pts files (as `facetrack landmarks` writes them) for
faces of GT_DIR. Only faces predicted in every directory are compared, so the
differences are paired: per face, NME(this) - NME(first), averaged, with its
standard error. On ~200 faces the unpaired spread of a mean NME is ~0.15
points, the paired one ~0.03, which is what makes small changes decidable.
NME: mean point-to-point error over the 68 points / outer-eye-corner distance.
--below X keeps only the faces whose NME, averaged over all the directories,
is under X (e.g. 0.05): the typical faces, without the hard ones whose large
errors dominate a mean (the test faces are mostly of that kind). The choice
is symmetric in the directories, so it favours none of them.
--regions adds each directory's paired difference by region (jaw 0-16, brows 17-26, nose
27-35, eyes 36-47, mouth 48-67: the region's mean point error over the same distance), to
tell where a change moves the fits.
"""
import sys
from pathlib import Path

import numpy as np

from aflw_yaw import REGIONS


def read_pts(path: Path) -> np.ndarray:
    text = path.read_text()
    body = text.split("{", 1)[1].split("}", 1)[0].split()
    return np.array(body, dtype=float).reshape(-1, 2)


# Each eye's corners and {upper, lower} lid pairs (0-based; as kEyes in
# src/landmarks/shape.h): the subject's left eye is points 42-47.
EYES = {"left": ((42, 45), ((43, 47), (44, 46))), "right": ((36, 39), ((37, 41), (38, 40)))}


def eye_aspect(points: np.ndarray, eye: str) -> float:
    """Mean lid gap of the eye's two lid pairs over its corner-to-corner width."""
    corners, lids = EYES[eye]
    width = np.linalg.norm(points[corners[0]] - points[corners[1]])
    gaps = [np.linalg.norm(points[u] - points[l]) for u, l in lids]
    return float(np.mean(gaps) / width) if width > 0 else 0.0


def point_errors(pred: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """Each point's error over the outer-eye-corner distance."""
    return np.linalg.norm(pred - truth, axis=1) / np.linalg.norm(truth[36] - truth[45])


def paired(diff: np.ndarray) -> str:
    se = diff.std(ddof=1) / np.sqrt(len(diff)) if len(diff) > 1 else 0.0
    return f"{100 * diff.mean():+.3f} +- {100 * se:.3f}"


def print_regions(dirs, per_point) -> None:
    """Per region, each later directory's paired difference to the first (per_point: faces x 68)."""
    print(f"by region, paired difference to the first (points): {' / '.join(REGIONS)}")
    for d in dirs[1:]:
        diff = per_point[d] - per_point[dirs[0]]
        print(f"{str(d):40s} " + " / ".join(paired(diff[:, list(r)].mean(1)) for r in REGIONS.values()))


def main() -> int:
    args = sys.argv[1:]
    below, regions = None, False
    while args[:1] in (["--below"], ["--regions"]):
        if args[0] == "--regions":
            regions, args = True, args[1:]
        elif len(args) > 1:
            below, args = float(args[1]), args[2:]
        else:
            break
    if len(args) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    gt = Path(args[0])
    dirs = [Path(d) for d in args[1:]]
    names = sorted(p.name for p in gt.glob("*.pts"))
    common = [n for n in names if all((d / n).is_file() for d in dirs)]
    if not common:
        print("no face is predicted in every directory", file=sys.stderr)
        return 1
    truth = {n: read_pts(gt / n) for n in common}
    per_point = {d: np.array([point_errors(read_pts(d / n), truth[n]) for n in common]) for d in dirs}
    errors = {d: e.mean(1) for d, e in per_point.items()}
    predicted = len(common)
    if below is not None:
        keep = np.mean([errors[d] for d in dirs], axis=0) < below
        errors = {d: e[keep] for d, e in errors.items()}
        per_point = {d: e[keep] for d, e in per_point.items()}
        common = [n for n, k in zip(common, keep) if k]
        if len(common) < 2:
            print(f"fewer than 2 faces with a mean NME under {below}", file=sys.stderr)
            return 1
    base = errors[dirs[0]]
    print(f"faces {len(common)} (of {len(names)}) predicted in all {len(dirs)} directories"
          + (f", of them {len(common)} of {predicted} with a mean NME over the directories under {below}"
             if below is not None else ""))
    print(f"{'predictions':40s} {'mean NME':>9s} {'median':>8s}  {'paired difference to the first':s}")
    for d in dirs:
        e = errors[d]
        print(f"{str(d):40s} {100 * e.mean():8.3f}% {100 * np.median(e):7.3f}%  {paired(e - base)} points")
    if regions and len(dirs) > 1:
        print_regions(dirs, per_point)
    return 0


if __name__ == "__main__":
    sys.exit(main())
