#!/usr/bin/env python3
"""How far the 300-W and AFLW2000-3D annotations place the 68 points apart, learned on fits.

usage: bench/landmarks/aflw_convention.py learn PRED_DIR OFFSETS [--folds K --exclude-fold J] [--max-yaw DEG] [--yaw-term]
       bench/landmarks/aflw_convention.py check PRED_DIR OFFSETS [--folds K --fold J] [--max-yaw DEG]
       (both take --data DIR, default ../shared/data/aflw2000/dev)

The two data sets annotate the same faces differently: 300-W's brows, jaw and eye corners sit
elsewhere than AFLW2000-3D's (3DDFA's re-annotation). A model trained on 300-W only (the shipped
frontal one) carries its annotation's places onto the AFLW faces, and a model trained on both
must split them (bench/landmarks/turned_heads.txt, fifty-first to fifty-third rounds).

`learn` takes a model's fits of the AFLW faces (PRED_DIR/NAME.pts, `facetrack landmarks --out`),
keeps the faces with |yaw| <= --max-yaw (default 30; all three angles within +-99) that were
found and are not in fold J, and writes OFFSETS: per point, the mean of (hand-annotated point -
fit) in the face's own frame (the label shape's centroid at 0, its rms radius 1, the line from
its left-hand eye to its right-hand eye along +x). Only the mean is learned: what varies from
face to face (a nod, a turn, a smile) stays in the labels. With --yaw-term the offsets are a + b
yaw / 30 (labels.csv's yaw, least squares), two more columns: AFLW2000-3D's jaw slides sideways with
the turn against 300-W's (0.21 of the shape's rms radius per 30 degrees, while the same model's jaw
error on 300-W faces moves 0.016: the annotation's, not the fit's; fifty-fourth round).

`check` adds OFFSETS to the fits of fold J's faces (each in the fit's own frame) and prints their
NME (sqrt(w*h) of the labelled points' box, as aflw_yaw.py) before and after, in all and by region:
how much of a model's error on the AFLW faces is the annotations' difference alone. A yaw term is
evaluated at the fit's own estimated yaw (profile_faces.estimated_yaw_deg), not the label's.

frontal_faces.py --convention-offsets OFFSETS subtracts the same offsets from the AFLW labels, so a
model learns those faces in 300-W's places.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

from aflw_yaw import REGIONS, fold_names, label_scale, protocol_yaws, read_pts, training_fold_faces
from profile_faces import estimated_yaw_deg


def face_frame(pts):
    """(scale, rotation) of a 68-point shape's frame, for vectors: to_frame(v) = rotation @ v / scale."""
    scale = float(np.sqrt(((pts - pts.mean(0)) ** 2).sum(1).mean()))
    eyes = pts[42:48].mean(0) - pts[36:42].mean(0)
    a = np.arctan2(eyes[1], eyes[0])
    rotation = np.array([[np.cos(a), np.sin(a)], [-np.sin(a), np.cos(a)]])
    return scale, rotation


def to_frame(pts, vectors):
    scale, rotation = face_frame(pts)
    return vectors @ rotation.T / scale


def from_frame(pts, vectors):
    scale, rotation = face_frame(pts)
    return scale * vectors @ rotation


def read_offsets(path):
    offsets = np.loadtxt(path)
    if offsets.shape not in ((68, 2), (68, 4)):
        sys.exit(f"{path}: expected 68 rows of dx dy [dx dy per 30 degrees of yaw], got shape {offsets.shape}")
    return offsets


def offsets_at(offsets, yaw_deg):
    """The 68 x 2 offsets at this yaw (a constant map has no yaw term)."""
    return offsets[:, :2] + (offsets[:, 2:] * yaw_deg / 30.0 if offsets.shape[1] == 4 else 0.0)


def map_to_300w(label_pts, offsets, yaw_deg=0.0):
    """An AFLW label shape (labelled yaw yaw_deg) moved to 300-W's places (the inverse of check's map)."""
    return label_pts - from_frame(label_pts, offsets_at(offsets, yaw_deg))


def kept_faces(pred_dir, data, names, max_yaw):
    yaw = protocol_yaws(data)
    for n in names:
        fit = pred_dir / f"{n}.pts"
        if n in yaw and abs(yaw[n]) <= max_yaw and fit.exists():
            yield yaw[n], read_pts(fit), read_pts(data / f"{n}.pts")


def nme(points_err, label_pts):
    return points_err / label_scale(label_pts)


def learn(args, data):
    names = training_fold_faces(data, args.folds, args.exclude_fold)
    faces = list(kept_faces(Path(args.pred_dir), data, names, args.max_yaw))
    if not faces:
        sys.exit("no found face to learn from")
    diffs = np.array([to_frame(label, label - fit).ravel() for _, fit, label in faces])
    if args.yaw_term:
        terms = np.array([[1.0, yaw / 30.0] for yaw, _, _ in faces])
        a, b = np.linalg.lstsq(terms, diffs, rcond=None)[0]
        offsets = np.hstack([a.reshape(68, 2), b.reshape(68, 2)])
        what = "a + b yaw/30 of (label - fit) per point in the face frame (columns: a, b)"
    else:
        offsets = diffs.mean(0).reshape(68, 2)
        what = "mean (label - fit) per point in the face frame"
    np.savetxt(args.offsets, offsets, fmt="%.6f", header=f"{what}, {len(faces)} faces")
    print(f"{args.offsets}: offsets learned on {len(diffs)} faces", file=sys.stderr)


def check(args, data):
    offsets = read_offsets(args.offsets)
    names = fold_names(data, args.folds, args.fold)  # all faces when --folds is 1
    before, after = [], []
    for _, fit, label in kept_faces(Path(args.pred_dir), data, names, args.max_yaw):
        moved = fit + from_frame(fit, offsets_at(offsets, estimated_yaw_deg(fit)))
        before.append(nme(np.linalg.norm(fit - label, axis=1), label))
        after.append(nme(np.linalg.norm(moved - label, axis=1), label))
    if not before:
        sys.exit("no found face to check")
    before, after = 100 * np.array(before), 100 * np.array(after)
    diff = (after.mean(1) - before.mean(1))
    print(f"{len(before)} faces |yaw| <= {args.max_yaw:g}: NME {before.mean():.3f}% -> {after.mean():.3f}% "
          f"(paired {diff.mean():+.3f} +- {diff.std(ddof=1) / np.sqrt(len(diff)):.3f})")
    for region, idx in REGIONS.items():
        idx = list(idx)
        print(f"  {region:6s} {before[:, idx].mean():.3f}% -> {after[:, idx].mean():.3f}%")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("action", choices=("learn", "check"))
    ap.add_argument("pred_dir")
    ap.add_argument("offsets")
    ap.add_argument("--data", default="../shared/data/aflw2000/dev")
    ap.add_argument("--max-yaw", type=float, default=30.0)
    ap.add_argument("--folds", type=int, default=1)
    ap.add_argument("--exclude-fold", type=int, default=-1)
    ap.add_argument("--fold", type=int, default=0)
    ap.add_argument("--yaw-term", action="store_true")
    args = ap.parse_args()
    data = Path(args.data)
    (learn if args.action == "learn" else check)(args, data)


if __name__ == "__main__":
    main()
