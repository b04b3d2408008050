#!/usr/bin/env python3
"""dlib's recipe on the shared AFLW2000 dev faces, for the turned-heads table beside facetrack's.

usage: python3 bench/peers/turned_heads_dlib.py OUT_DIR [--data DIR] [--all-boxes]

Runs dlib's HOG detector (no upsampling, the largest box, as bench/peers/peers.sh runs it) and its
68-point predictor (Debian libdlib-data) on every NAME.jpg of --data (default the shared dev
half) and writes OUT_DIR/NAME.pts (300-W format, 1-based) for each face it finds; an image
without a detection gets no file. dlib was never trained on these faces, so every face counts
(no folds). Score it beside facetrack's pooled held-out predictions of
bench/landmarks/turned_heads_cv.sh with the same script and the same faces:
  python3 bench/landmarks/aflw_yaw.py WORK/pred_Q0 OUT_DIR
(one table each, then the paired difference on the faces both find).
--all-boxes also writes the fit of every other box as NAME.face2.pts, NAME.face3.pts, ...
(the largest stays NAME.pts), for the labelled-face protocol (aflw_yaw.py --match D, as
`facetrack landmarks --faces N`; bench/landmarks/turned_heads.txt, eighteenth round).
"""
import argparse
import sys
from pathlib import Path

import cv2

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from peers_lib import DlibPeer, pick_face, write_pts  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--data", default=str(HERE.parents[1] / ".." / "shared" / "data" / "aflw2000" / "dev"))
    ap.add_argument("--all-boxes", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    peer = DlibPeer()
    images = sorted(Path(args.data).glob("*.jpg"))
    found = 0
    for image in images:
        rgb = cv2.cvtColor(cv2.imread(str(image)), cv2.COLOR_BGR2RGB)
        gray = cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY)
        boxes = peer.detect_all(gray)
        if not boxes:
            continue
        first = pick_face(boxes, gray.shape)
        pts, _ = peer.fit(gray, rgb, first)
        write_pts(out / (image.stem + ".pts"), pts)
        found += 1
        others = [b for b in boxes if b != first] if args.all_boxes else []
        for k, box in enumerate(sorted(others, key=lambda b: -b[2] * b[3]), start=2):
            write_pts(out / f"{image.stem}.face{k}.pts", peer.fit(gray, rgb, box)[0])
    print(f"{found} of {len(images)} images: dlib landmarks written to {out}")


if __name__ == "__main__":
    main()
