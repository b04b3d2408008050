#!/usr/bin/env python3
"""Face detection time on 640x480 frames: facetrack's searches against dlib's
HOG detector, side by side in one run, as ratios.

The frames are the ones `facetrack bench-landmarks` builds: each face image
scaled to fit 640x480 and centred on mid-gray. Rounds alternate (facetrack,
dlib, facetrack, dlib, ...) so that both see the same machine load; each
figure is the median CPU milliseconds per frame on one thread, and the ratio is
taken per round, then its median over rounds is printed.

facetrack's figures are bench-landmarks' lines: the upright cascade search
("detection ms on 640x480") and the CNN detector ("CNN detector ms"), which the
tracker runs on alternate search frames (the cycle: upright, turned, tilted,
...). dlib: get_frontal_face_detector() with no upsampling (its common use on
webcam frames), on the same frames.

usage: python3 bench/detect/detect_speed.py BUILD_DIR [--data DIR] [--faces N] [--rounds R]
"""
import argparse
import os
import re
import shutil
import subprocess
import tempfile
import time

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))


def vga_frame(gray):
    frame = np.full((480, 640), 128, np.uint8)
    s = min(480.0 / gray.shape[0], 640.0 / gray.shape[1])
    scaled = cv2.resize(gray, None, fx=s, fy=s, interpolation=cv2.INTER_LINEAR)
    y, x = (480 - scaled.shape[0]) // 2, (640 - scaled.shape[1]) // 2
    frame[y:y + scaled.shape[0], x:x + scaled.shape[1]] = scaled
    return frame


def dlib_ms(frames):
    import dlib
    detector = dlib.get_frontal_face_detector()
    times = []
    for f in frames:
        t = time.process_time()
        detector(f, 0)
        times.append(1000.0 * (time.process_time() - t))
    return float(np.median(times))


def facetrack_ms(cli, data):
    out = subprocess.run([cli, "bench-landmarks", "--data", data, "--repeat", "1"], check=True,
                         capture_output=True, text=True).stdout
    def line(label):
        m = re.search(re.escape(label) + r"\s+([0-9.]+)", out)
        return float(m.group(1)) if m else float("nan")
    return line("detection ms on 640x480 "), line("CNN detector ms on 640x480")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("build")
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "aflw2000", "dev"))
    ap.add_argument("--faces", type=int, default=100)
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    cli = os.path.join(args.build, "tools", "facetrack")
    names = sorted(f[:-4] for f in os.listdir(args.data) if f.endswith(".pts"))[: args.faces]
    work = tempfile.mkdtemp()
    try:
        for n in names:  # the same faces for both: bench-landmarks reads NAME.jpg + NAME.pts
            for ext in (".jpg", ".pts"):
                os.symlink(os.path.join(os.path.abspath(args.data), n + ext), os.path.join(work, n + ext))
        frames = [vga_frame(cv2.imread(os.path.join(args.data, n + ".jpg"), cv2.IMREAD_GRAYSCALE)) for n in names]
        rows = []
        for r in range(args.rounds):
            upright, cnn = facetrack_ms(cli, work)
            dlib = dlib_ms(frames)
            rows.append((upright, cnn, dlib))
            print(f"round {r + 1}: facetrack upright cascade {upright:.2f} ms, CNN detector {cnn:.2f} ms; "
                  f"dlib HOG {dlib:.2f} ms  (CPU medians over {len(frames)} frames)")
        rows = np.array(rows)
        print(f"dlib / facetrack upright cascade: {np.median(rows[:, 2] / rows[:, 0]):.1f}x;  "
              f"dlib / facetrack CNN detector: {np.median(rows[:, 2] / rows[:, 1]):.1f}x  "
              f"(median of {args.rounds} rounds' ratios)")
    finally:
        shutil.rmtree(work)


if __name__ == "__main__":
    main()
