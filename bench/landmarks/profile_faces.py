#!/usr/bin/env python3
"""The training faces of the profile model: turned faces, all turned one way.

usage: bench/landmarks/profile_faces.py OUT_DIR --aflw DIR [--w300 DIR] [--min-yaw DEG]
                                        [--w300-min-yaw DEG] [--twice-from DEG] [--nose left|right]
                                        [--folds K --exclude-fold J] [--turned DIR]

Keeps the AFLW2000 faces of --aflw whose |yaw| (labels.csv; all three angles
within +-99 degrees) is at least --min-yaw (default 25), and, with --w300, the
300-W faces whose yaw estimated from their annotated points is (the nose tip's
place between the jaw outline's extremes, as facetrack's estimated_yaw_deg()
does; --w300-min-yaw sets their bound apart, since the 300-W set holds many faces
turned 10-25 degrees that would swamp a profile model). A face whose nose points
the other way than --nose (default left: the side opencv-data's profile cascade
finds) is written mirrored (image flipped,
points mirrored with the 68-point left/right map), so the model trains on one
view; the others are linked. --folds K --exclude-fold J leaves out AFLW fold J
(face i of the name-sorted list is in fold i % K, as bench/landmarks/aflw_yaw.py
counts them): the faces that fold's model is measured on. --twice-from DEG writes
every kept face whose |yaw| is at least DEG twice (the copy as NAME_2): the
trainer gives each copy its own starts, so those faces weigh twice in the
regression (turned_heads.txt, forty-first round). --turned DIR adds the faces
`facetrack turn-stills` wrote there (DIR/turned.csv: name, source, yaw_deg) whose
source face is one of the kept folds' and whose turned |yaw| is at least --min-yaw,
each once (turned_heads.txt, forty-eighth round).
"""
import argparse
import csv
import os
import sys
from pathlib import Path

import cv2
import numpy as np

from aflw_yaw import protocol_yaws, read_pts, training_fold_faces

MIRROR = (list(range(16, -1, -1)) + list(range(26, 16, -1)) + [27, 28, 29, 30] + [35, 34, 33, 32, 31]
          + [45, 44, 43, 42, 47, 46, 39, 38, 37, 36, 41, 40]
          + [54, 53, 52, 51, 50, 49, 48, 59, 58, 57, 56, 55] + [64, 63, 62, 61, 60, 67, 66, 65])


def write_pts(path, pts):
    body = "\n".join(f"{x:.3f} {y:.3f}" for x, y in pts)
    Path(path).write_text(f"version: 1\nn_points: 68\n{{\n{body}\n}}\n")


def estimated_yaw_deg(pts):
    """Yaw from 2D points, > 0 = nose towards the image left (AFLW's sign); see estimated_yaw_deg() in C++."""
    jaw = pts[0:17, 0]
    span = max(jaw.max() - jaw.min(), 1e-6)
    return -66.0 * ((pts[30, 0] - jaw.min()) / span - 0.5)


def image_of(pts):
    """The image beside a .pts file (NAME.jpg or NAME.png), or None."""
    return next((p for p in (pts.with_suffix(".jpg"), pts.with_suffix(".png")) if p.exists()), None)


def put(out, name, image, pts, flip):
    if not flip:
        for ext, src in ((".pts", pts), (image.suffix, image)):
            dst = out / f"{name}{ext}"
            if ext == ".pts":
                write_pts(dst, read_pts(src))
            elif not dst.exists():
                os.symlink(os.path.abspath(src), dst)
        return
    img = cv2.imread(str(image), cv2.IMREAD_UNCHANGED)
    cv2.imwrite(str(out / f"{name}_m.png"), cv2.flip(img, 1))
    p = read_pts(pts)
    m = p[MIRROR].copy()
    m[:, 0] = img.shape[1] + 1 - m[:, 0]
    write_pts(out / f"{name}_m.pts", m)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--aflw", required=True)
    ap.add_argument("--w300")
    ap.add_argument("--min-yaw", type=float, default=25.0)
    ap.add_argument("--w300-min-yaw", type=float, help="the 300-W faces' least |yaw| (default --min-yaw)")
    ap.add_argument("--twice-from", type=float, help="write faces at |yaw| >= this twice (default: once)")
    ap.add_argument("--nose", choices=("left", "right"), default="left")
    ap.add_argument("--folds", type=int, default=1)
    ap.add_argument("--exclude-fold", type=int, default=-1)
    ap.add_argument("--turned", help="a `facetrack turn-stills` output directory to add from")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    aflw = Path(args.aflw)
    yaw = protocol_yaws(aflw)
    kept = {"aflw": 0, "w300": 0, "turned": 0, "mirrored": 0, "twice": 0}
    want_left = args.nose == "left"

    def keep(name, image, pts, y, once=False):
        flip = (y > 0) != want_left
        twice = not once and args.twice_from is not None and abs(y) >= args.twice_from
        for copy in ([name, name + "_2"] if twice else [name]):
            put(out, copy, image, pts, flip)
        kept["mirrored"] += flip
        kept["twice"] += twice
    training = training_fold_faces(aflw, args.folds, args.exclude_fold)
    for n in training:
        if n not in yaw or abs(yaw[n]) < args.min_yaw:
            continue
        keep(n, aflw / f"{n}.jpg", aflw / f"{n}.pts", yaw[n])
        kept["aflw"] += 1
    if args.turned:
        turned = Path(args.turned)
        sources = set(training)
        with open(turned / "turned.csv") as f:
            for row in csv.DictReader(f):
                y = float(row["yaw_deg"])
                if row["source"] not in sources or abs(y) < args.min_yaw:
                    continue
                keep(row["name"], turned / f"{row['name']}.jpg", turned / f"{row['name']}.pts", y, once=True)
                kept["turned"] += 1
    if args.w300:
        w300 = Path(args.w300)
        for pts in sorted(w300.glob("*.pts")):
            y = estimated_yaw_deg(read_pts(pts))
            if abs(y) < (args.min_yaw if args.w300_min_yaw is None else args.w300_min_yaw):
                continue
            image = image_of(pts)
            if image is None:
                continue
            keep("w300_" + pts.stem, image, pts, y)
            kept["w300"] += 1
    print(f"{out}: {kept['aflw']} AFLW faces, {kept['turned']} turned copies, {kept['w300']} 300-W faces, "
          f"{kept['mirrored']} of them mirrored"
          + (f", {kept['twice']} written twice" if args.twice_from is not None else ""), file=sys.stderr)


if __name__ == "__main__":
    main()
