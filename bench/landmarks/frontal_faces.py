#!/usr/bin/env python3
"""The training faces of a frontal model that also learns from AFLW2000 faces or nodded copies.

usage: bench/landmarks/frontal_faces.py OUT_DIR --w300 DIR [--aflw DIR] [--max-yaw DEG]
                                        [--max-tilt DEG] [--w300-twice] [--convention-offsets FILE]
                                        [--folds K --exclude-fold J] [--nodded DIR] [--lids-from FITS]

Links every 300-W face of --w300 under its own name, then adds the AFLW2000 faces of
--aflw whose three angles (labels.csv) are within +-99 degrees and whose |yaw| is at most
--max-yaw (default 45) and, with --max-tilt, whose |pitch| and |roll| are at most it
(turned_heads.txt, fifty-first round: a face on its side starts upright from its
box; F30's fold model whose AFLW faces held 7 with |roll| > 45 fitted the 300-W
faces 0.42 points worse, the other, with 1, 0.04), with their hand-annotated points, as zz_aflw_NAME: the prefix
sorts them after every 300-W name, so the trainer's held-out tenth of the 300-W faces
(every 10th face by name) is the same 202 faces as the shipped model's. The trainer
mirrors every face itself. --w300-twice links each 300-W face a second time as
zy_again_NAME (sorted after the 300-W names, before the AFLW ones), except the faces of
the trainer's held-out tenth, so that the AFLW faces' share halves (turned_heads.txt,
fifty-third round) and no held-out face is trained on. --convention-offsets FILE (written by
bench/landmarks/aflw_convention.py learn) moves each AFLW face's labelled points to where 300-W
annotates them (fifty-fourth round; with a yaw term, at the face's labelled yaw), so the model learns those faces' poses and shapes without
the two annotations' difference. --folds K --exclude-fold J leaves out AFLW fold J (face i of
the name-sorted list is in fold i % K, as bench/landmarks/aflw_yaw.py counts them).
--nodded DIR adds the copies `facetrack turn-stills --nod` wrote there (DIR/turned.csv) from
300-W faces outside the trainer's held-out tenth, as zx_nod_NAME (sorted after the 300-W names,
before the others; fifty-fifth round); without --aflw no AFLW face is added.
--lids-from FITS (fifty-eighth round) gives each AFLW face the eyelids of FITS/NAME.pts (a 300-W
model's fits, `facetrack landmarks --out FITS`): AFLW2000-3D's lids are a fitted 3D face's and read
open whatever the photo shows, so the model would learn to read shut eyes as open. Each eye's four lid
points are carried onto the face's own eye corners by the similarity that maps the fit's corners onto
them; a face without a fit keeps its labelled lids.
"""
import argparse
import csv
import sys
from pathlib import Path

from aflw_convention import map_to_300w, read_offsets
from aflw_yaw import protocol_yaws, read_pts, training_fold_faces
from profile_faces import image_of, put, write_pts

# Per eye: its two corners, then its four lid points (iBUG order, 0-based).
EYES = ((36, 39, (37, 38, 40, 41)), (42, 45, (43, 44, 46, 47)))


def label_tilts(data):
    """The larger of |pitch| and |roll| of each face (labels.csv)."""
    with open(data / "labels.csv") as f:
        return {row["name"]: max(abs(float(row["pitch_deg"])), abs(float(row["roll_deg"]))) for row in csv.DictReader(f)}


def with_fitted_lids(label_pts, fit_pts):
    """label_pts with each eye's lids taken from fit_pts, mapped by the similarity fit corners -> label corners."""
    out = label_pts.copy()
    for a, b, lids in EYES:
        fit_a, fit_b = complex(*fit_pts[a]), complex(*fit_pts[b])
        if abs(fit_b - fit_a) < 1e-6:
            continue
        scale = (complex(*label_pts[b]) - complex(*label_pts[a])) / (fit_b - fit_a)
        for i in lids:
            z = complex(*label_pts[a]) + scale * (complex(*fit_pts[i]) - fit_a)
            out[i] = (z.real, z.imag)
    return out


def add_nodded(out, nodded, held_out):
    """Links turn-stills' copies whose source face is not held out; returns how many."""
    kept = 0
    with open(nodded / "turned.csv") as f:
        for row in csv.DictReader(f):
            if row["source"] in held_out:
                continue
            put(out, "zx_nod_" + row["name"], nodded / f"{row['name']}.jpg", nodded / f"{row['name']}.pts", False)
            kept += 1
    return kept


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--w300", required=True)
    ap.add_argument("--aflw")
    ap.add_argument("--nodded")
    ap.add_argument("--max-yaw", type=float, default=45.0)
    ap.add_argument("--max-tilt", type=float, default=99.0)
    ap.add_argument("--w300-twice", action="store_true")
    ap.add_argument("--convention-offsets")
    ap.add_argument("--folds", type=int, default=1)
    ap.add_argument("--exclude-fold", type=int, default=-1)
    ap.add_argument("--lids-from")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    w300 = Path(args.w300)
    kept_w300, held_out = 0, set()
    for pts in sorted(w300.glob("*.pts")):
        image = image_of(pts)
        if image is not None:
            put(out, pts.stem, image, pts, False)
            if kept_w300 % 10 == 0:  # every 10th by name is the trainer's held-out face
                held_out.add(pts.stem)
            elif args.w300_twice:
                put(out, "zy_again_" + pts.stem, image, pts, False)
            kept_w300 += 1
    kept_nodded = add_nodded(out, Path(args.nodded), held_out) if args.nodded else 0
    if args.aflw is None:
        print(f"{out}: {kept_w300} 300-W faces, {kept_nodded} nodded copies", file=sys.stderr)
        return
    aflw = Path(args.aflw)
    yaw = protocol_yaws(aflw)
    tilt = label_tilts(aflw)
    offsets = read_offsets(args.convention_offsets) if args.convention_offsets else None
    fits = Path(args.lids_from) if args.lids_from else None
    kept_aflw, labelled_lids = 0, 0
    for n in training_fold_faces(aflw, args.folds, args.exclude_fold):
        if n not in yaw or abs(yaw[n]) > args.max_yaw or tilt[n] > args.max_tilt:
            continue
        put(out, "zz_aflw_" + n, aflw / f"{n}.jpg", aflw / f"{n}.pts", False)
        kept_aflw += 1
        if offsets is None and fits is None:
            continue  # the labels as they are (put linked them)
        pts = read_pts(aflw / f"{n}.pts")
        if offsets is not None:
            pts = map_to_300w(pts, offsets, yaw[n])
        if fits is not None:
            if (fits / f"{n}.pts").exists():
                pts = with_fitted_lids(pts, read_pts(fits / f"{n}.pts"))
            else:
                labelled_lids += 1
        write_pts(out / f"zz_aflw_{n}.pts", pts)
    lids = f" ({labelled_lids} without a fit keep their labelled lids)" if fits is not None else ""
    print(f"{out}: {kept_w300} 300-W faces, {kept_nodded} nodded copies, {kept_aflw} AFLW faces{lids}", file=sys.stderr)


if __name__ == "__main__":
    main()
