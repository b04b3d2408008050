#!/usr/bin/env python3
"""The 3D kernel's eye closures on real annotated faces with shut and open eyes.

usage: bench/eyes/eye_closure_faces.py [--build BUILD_DIR] [--data DIR] [--pred PRED_DIR]

Picks from DIR (default: the training faces) the faces whose annotation shows
both eyes shut (lid gap under 0.1 of the eye's width on both eyes, the eye
aspect ratio) and, for contrast, those with both eyes open (over 0.25), fits
the 3D kernel to each face's landmarks (`facetrack kernel-eval --faces`: the
face as a still sequence, its annotation as landmarks of unknown origin) and
prints, per group, how the reported per-eye closures (ft_state.au: 1 shut, 0
neutral) are distributed and how many reach FT_EYE_CLOSED_AT (0.6, the head
mouse's default `eye_closed_on`; also 0.5). Faces with one eye shut (under 0.1)
and the other open (over 0.25) are winks: the share whose shut eye reads at or
above 0.6 and the open one below it is printed first. With --pred, the landmarks are a landmark model's
predictions instead (NAME.pts as `facetrack landmarks` writes them, e.g. the
pooled held-out predictions of bench/landmarks/landmarks_cv.sh), so the whole chain runs
on faces the model never trained on; the groups are still chosen by the
annotation. There is no video of closed eyes here: these stills are the real
closed eyes the kernel can be checked on.
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "landmarks"))
from landmarks_paired import eye_aspect, read_pts  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
EYE_CLOSED_ON = 0.6  # FT_EYE_CLOSED_AT: ft_state's events and the mouse's default eye_closed_on
SHUT_BELOW, OPEN_ABOVE = 0.10, 0.25



def fit(cli, faces, data, pred, tmp):
    """Runs the kernel on the chosen faces; returns {name: (left, right)} closures."""
    work = Path(tmp) / "faces"
    work.mkdir()
    for name in faces:
        (work / f"{name}.jpg").symlink_to((data / f"{name}.jpg").resolve())
        (work / f"{name}.pts").symlink_to(((pred or data) / f"{name}.pts").resolve())
    poses = Path(tmp) / "poses.csv"
    subprocess.run([str(cli), "kernel-eval", "--faces", str(work), "--poses", str(poses)], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(poses, newline="") as f:
        return {r["face"]: (float(r["left_eye_closed"]), float(r["right_eye_closed"])) for r in csv.DictReader(f)}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--data", default=str(ROOT.parent / "shared/data/faces300w/train"))
    ap.add_argument("--pred")
    args = ap.parse_args()
    cli = Path(args.build) / "tools" / "facetrack"
    if not cli.exists():
        sys.exit(f"bench/eyes/eye_closure_faces.py: {cli} not built")
    data, pred = Path(args.data), Path(args.pred) if args.pred else None
    groups = {"both eyes shut": [], "both eyes open": [], "one eye shut": []}
    shut_eye = {}
    for pts in sorted(data.glob("*.pts")):
        name = pts.stem
        if not (data / f"{name}.jpg").exists() or (pred and not (pred / f"{name}.pts").exists()):
            continue
        points = read_pts(pts)
        left, right = eye_aspect(points, "left"), eye_aspect(points, "right")
        if max(left, right) < SHUT_BELOW:
            groups["both eyes shut"].append(name)
        elif min(left, right) > OPEN_ABOVE:
            groups["both eyes open"].append(name)
        elif min(left, right) < SHUT_BELOW and max(left, right) > OPEN_ABOVE:
            groups["one eye shut"].append(name)
            # eye_aspect's "left" is points 42-47, the subject's left: index 0 of ft's (left, right) closures.
            shut_eye[name] = 0 if left < right else 1
    source = f"predictions in {os.path.relpath(pred, ROOT)}" if pred else "annotations"
    print(f"# {os.path.relpath(data, ROOT)}: kernel fitted to the {source}; eyes shut = lid gap < {SHUT_BELOW} of the eye width "
          f"(annotation), open = > {OPEN_ABOVE}")
    with tempfile.TemporaryDirectory() as tmp:
        closures = fit(cli, groups["both eyes shut"] + groups["both eyes open"] + groups["one eye shut"], data, pred, tmp)
    winks = [n for n in groups["one eye shut"] if n in closures]
    read = [n for n in winks if closures[n][shut_eye[n]] >= EYE_CLOSED_ON > closures[n][1 - shut_eye[n]]]
    if winks:
        print(f"one eye shut (a wink): {len(read)} of {len(winks)} faces ({100.0 * len(read) / len(winks):.1f}%) read the shut "
              f"eye >= {EYE_CLOSED_ON} and the open one below it")
    for group, names in groups.items():
        values = np.array([c for n in names if n in closures for c in closures[n]])
        if values.size == 0:
            print(f"{group}: no face fitted")
            continue
        faces = len(values) // 2
        q = np.percentile(values, [5, 25, 50, 75, 95])
        over = ", ".join(f">= {t}: {int((values >= t).sum())}" for t in (EYE_CLOSED_ON, 0.5))
        print(f"{group}: {faces} faces ({len(names) - faces} not tracked), per-eye closure 5/25/50/75/95th percentile "
              f"{q[0]:.2f} / {q[1]:.2f} / {q[2]:.2f} / {q[3]:.2f} / {q[4]:.2f}; of {len(values)} eyes {over}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
