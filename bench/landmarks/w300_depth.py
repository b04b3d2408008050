#!/usr/bin/env python3
"""300-W training faces given a depth per point, as turn-stills' labelled stills.

usage: bench/landmarks/w300_depth.py OUT_DIR --w300 DIR [--every K --offset J] [--skip-every E]

`facetrack turn-stills` warps a photo by its face's 3D points (labels.csv in the shared
AFLW2000-3D format: x, y in 0-based pixels, z larger = nearer the camera). The 300-W faces carry
2D points only, so this gives each one a depth: the kernel's learned 68-point neutral face
(src/face3d/learned_landmarks.cpp, `facetrack learn-geometry`'s output) is fitted to the
annotated points by weak perspective (least squares affine map, made a scaled rotation), and each
point keeps its annotated x, y with the fitted face's depth at it. The angles written are that
fit's, in the shared data's convention (rotation head -> x right, y up, z to the camera:
Rx(-pitch) Ry(-yaw) Rz(-roll)); turn-stills only filters on them. The learned face is a mean
shape: a person's own depth (a long nose, a flat face) is not known.

Writes OUT_DIR/labels.csv and links NAME.jpg|png and NAME.pts for the 300-W faces of --w300,
sorted by name, whose index i satisfies i % K == J (default every face) and i % E != 0 (--skip-every
E: leave out the trainer's held-out tenth with E = 10; default 0, none left out).
"""
import argparse
import csv
import os
import re
import sys
from pathlib import Path

import numpy as np

from aflw_yaw import read_pts
from profile_faces import image_of

TABLE = Path(__file__).resolve().parents[2] / "src" / "face3d" / "learned_landmarks.cpp"


def learned_face():
    """The 68 x 3 neutral points of the generated table (x right, y up, z to the viewer)."""
    text = TABLE.read_text()
    body = text[text.index("kPositions[][3] = {"):]
    rows = re.findall(r"\{(-?[\d.]+), (-?[\d.]+), (-?[\d.]+)\}", body[:body.index("};")])
    face = np.asarray(rows, dtype=float)
    if face.shape != (68, 3):
        sys.exit(f"{TABLE}: expected 68 points, read {face.shape[0]}")
    return face


def weak_perspective(face, pts):
    """(scale, rotation 3 x 3) of the face's best weak-perspective fit to pts (image y down)."""
    model = face - face.mean(0)
    image = pts - pts.mean(0)
    image = np.column_stack([image[:, 0], -image[:, 1]])  # y up, as the model
    m = np.linalg.lstsq(model, image, rcond=None)[0].T  # 2 x 3
    u, s, vt = np.linalg.svd(m, full_matrices=False)
    rows = u @ vt
    rotation = np.vstack([rows, np.cross(rows[0], rows[1])])
    return float(s.mean()), rotation


def aflw_angles(rotation):
    """yaw, pitch, roll (degrees) with rotation = Rx(-pitch) Ry(-yaw) Rz(-roll)."""
    # With a = -pitch, b = -yaw, c = -roll: R[0,2] = sin b, R[1,2] = -sin a cos b, R[2,2] = cos a cos b,
    # R[0,1] = -cos b sin c, R[0,0] = cos b cos c.
    b = np.arcsin(np.clip(rotation[0, 2], -1.0, 1.0))
    a = np.arctan2(-rotation[1, 2], rotation[2, 2])
    c = np.arctan2(-rotation[0, 1], rotation[0, 0])
    return -np.degrees(b), -np.degrees(a), -np.degrees(c)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("--w300", required=True)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--offset", type=int, default=0)
    ap.add_argument("--skip-every", type=int, default=0)
    args = ap.parse_args()
    if args.every < 1 or not 0 <= args.offset < args.every or args.skip_every < 0:
        sys.exit("--every K >= 1, 0 <= --offset J < K and --skip-every E >= 0 are required")
    face = learned_face()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for i, pts_path in enumerate(sorted(Path(args.w300).glob("*.pts"))):
        image = image_of(pts_path)
        if image is None or i % args.every != args.offset or (args.skip_every and i % args.skip_every == 0):
            continue
        pts = read_pts(pts_path) - 1.0  # 300-W's points are 1-based
        scale, rotation = weak_perspective(face, pts)
        depth = scale * (face - face.mean(0)) @ rotation[2]
        for src, dst in ((image, out / f"{pts_path.stem}{image.suffix}"), (pts_path, out / pts_path.name)):
            if not dst.exists():
                os.symlink(os.path.abspath(src), dst)
        row = [pts_path.stem] + [f"{v:.4f}" for v in aflw_angles(rotation)]
        for (x, y), z in zip(pts, depth):
            row += [f"{x:.3f}", f"{y:.3f}", f"{z:.3f}"]
        rows.append(row)
    with open(out / "labels.csv", "w", newline="\n") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["name", "yaw_deg", "pitch_deg", "roll_deg"] + [f"{a}{p}" for p in range(68) for a in "xyz"])
        w.writerows(rows)
    print(f"{out}: {len(rows)} 300-W faces with a depth per point", file=sys.stderr)


if __name__ == "__main__":
    main()
