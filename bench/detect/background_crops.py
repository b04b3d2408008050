#!/usr/bin/env python3
"""Face-free crops of annotated photos, to count a detector's false faces.

usage: bench/detect/background_crops.py DATA_DIR OUT_DIR [--min-side PX]

For every image of DATA_DIR (300-W layout: NAME.jpg/png + NAME.pts; AFW and
HELEN images with several faces carry one .pts per face, NAME_K), keeps the
largest strip along one image edge (left, right, top or bottom) that stays
clear of the box around all of that image's annotated faces grown by 30% of
its width, if both sides are at least --min-side pixels (default 80), and
writes it as OUT_DIR/NAME.png (gray). People nobody annotated can still be in
a strip, so a found face is not necessarily a false one.
"""
import argparse
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "landmarks"))
from landmarks_paired import read_pts  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("data")
    ap.add_argument("out")
    ap.add_argument("--min-side", type=int, default=80)
    args = ap.parse_args()
    data, out = Path(args.data), Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    written = 0
    for pts_path in sorted(data.glob("*.pts")):
        name = pts_path.stem
        image_path = next((p for p in (data / f"{name}.jpg", data / f"{name}.png") if p.exists()), None)
        if image_path is None:
            continue
        img = cv2.imread(str(image_path), cv2.IMREAD_GRAYSCALE)
        stem = name.rsplit("_", 1)[0]
        faces = list(data.glob(stem + "_*.pts")) if name.startswith(("afw", "helen")) else [pts_path]
        points = np.vstack([read_pts(p) for p in faces])
        h, w = img.shape
        x0, y0 = points.min(0)
        x1, y1 = points.max(0)
        m = 0.3 * (x1 - x0)
        strips = [(0, 0, int(x0 - m), h), (int(x1 + m), 0, w, h), (0, 0, w, int(y0 - m)), (0, int(y1 + m), w, h)]
        left, top, right, bottom = max(strips, key=lambda s: max(0, s[2] - s[0]) * max(0, s[3] - s[1]))
        left, top = max(0, left), max(0, top)
        if min(right - left, bottom - top) < args.min_side:
            continue
        cv2.imwrite(str(out / f"{name}.png"), img[top:bottom, left:right])
        written += 1
    print(f"{written} background strips written to {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
