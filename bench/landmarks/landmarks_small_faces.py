#!/usr/bin/env python3
"""Writes a copy of a 300-W face directory with every face reduced to webcam size.

    python3 bench/landmarks/landmarks_small_faces.py SRC_DIR OUT_DIR [--iod LO HI]

Training faces are large (median inter-ocular distance 123 px between the outer
eye corners) while a face 50-100 cm from a 640x480 webcam spans about 40-90 px.
Each image whose face is larger than its target is reduced with area averaging
(what a smaller sensor footprint does) so that the outer-eye-corner distance
becomes a target drawn from [LO, HI] (default 40-90 px), the same for a given
file name on every run; the .pts points are scaled with it (1-based, pixel
centres). Faces already smaller are copied unchanged. Used to compare landmark
models on the held-out faces at the sizes the tracker meets (docs/landmarks.md).
"""
import argparse
import os
import sys
import zlib

import cv2
import numpy as np


def read_pts(path):
    with open(path) as f:
        lines = [l.strip() for l in f]
    start = lines.index("{") + 1
    end = lines.index("}")
    pts = np.array([[float(v) for v in l.split()] for l in lines[start:end]])
    if pts.shape != (68, 2):
        raise ValueError(f"{path}: {pts.shape[0]} points, 68 expected")
    return pts


def write_pts(path, pts):
    with open(path, "w") as f:
        f.write("version: 1\nn_points: 68\n{\n")
        for x, y in pts:
            f.write(f"{x:.3f} {y:.3f}\n")
        f.write("}\n")


def target_iod(name, lo, hi):
    u = (zlib.crc32(name.encode()) & 0xFFFFFFFF) / 2.0**32
    return lo + u * (hi - lo)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("src")
    ap.add_argument("out")
    ap.add_argument("--iod", nargs=2, type=float, default=[40.0, 90.0], metavar=("LO", "HI"))
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    reduced = kept = 0
    for entry in sorted(os.listdir(a.src)):
        name, ext = os.path.splitext(entry)
        if ext.lower() not in (".jpg", ".png"):
            continue
        pts_path = os.path.join(a.src, name + ".pts")
        if not os.path.exists(pts_path):
            continue
        img = cv2.imread(os.path.join(a.src, entry), cv2.IMREAD_GRAYSCALE)
        if img is None:
            print(f"{entry}: unreadable, skipped", file=sys.stderr)
            continue
        pts = read_pts(pts_path)
        iod = float(np.linalg.norm(pts[36] - pts[45]))
        scale = target_iod(name, *a.iod) / iod
        if scale < 1.0:
            size = (max(1, round(img.shape[1] * scale)), max(1, round(img.shape[0] * scale)))
            sx, sy = size[0] / img.shape[1], size[1] / img.shape[0]
            img = cv2.resize(img, size, interpolation=cv2.INTER_AREA)
            # 1-based pixel centres: x0 = x - 1, x0' = (x0 + 0.5) s - 0.5.
            pts = np.column_stack([(pts[:, 0] - 0.5) * sx + 0.5, (pts[:, 1] - 0.5) * sy + 0.5])
            reduced += 1
        else:
            kept += 1
        cv2.imwrite(os.path.join(a.out, name + ".png"), img)
        write_pts(os.path.join(a.out, name + ".pts"), pts)
    print(f"{reduced} faces reduced, {kept} already small enough, written to {a.out}")


if __name__ == "__main__":
    main()
