#!/usr/bin/env python3
"""Where the 68 points lie relative to the CNN face detector's square, on the
shared AFLW2000 dev faces (CnnBoxCalibration in src/detect/cnn_face_detector.h).

The detector's square (centre cx, cy, side s) is taken as facetrack's
CnnFaceDetector computes it: the gray image padded to a square, reduced to
224x224, the best local maximum of the score map whose centre lies inside the
labelled points' bounding box. Printed per fold (the two halves of the faces
sorted by name, as bench/landmarks/turned_heads_cv.sh splits them) and over
all: the medians of (points' box centre y - cy) / s and points' box width / s,
by |yaw| bin and over all bins.

usage: python3 bench/detect/cnn_box_calibration.py [--data DIR] [--model FILE.onnx]
"""
import argparse
import csv
import os

import cv2
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
MEAN = np.array([0.485, 0.456, 0.406], np.float32)
STD = np.array([0.229, 0.224, 0.225], np.float32)
SIZE = 224


def squares(net, gray, min_score=0.2, count=3):
    side = max(gray.shape)
    square = cv2.copyMakeBorder(gray, 0, side - gray.shape[0], 0, side - gray.shape[1], cv2.BORDER_CONSTANT, value=0)
    small = cv2.resize(square, (SIZE, SIZE), interpolation=cv2.INTER_LINEAR).astype(np.float32) / 255.0
    blob = np.stack([(small - MEAN[c]) / STD[c] for c in range(3)])[None]
    net.setInput(blob)
    out, pooled = net.forward(["output", "maxpool"])
    score = out[0, 0]
    peaks = np.flatnonzero((score == pooled[0, 0]) & (score >= min_score))
    peaks = peaks[np.argsort(-score.ravel()[peaks])][:count]
    to_image = side / SIZE
    for cell in peaks:
        y, x = divmod(int(cell), SIZE // 4)
        yield 4 * x * to_image, 4 * y * to_image, 2 * out[0, 1, y, x] * 0.5 * SIZE * to_image


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data", "aflw2000", "dev"))
    ap.add_argument("--model", default=os.path.join(ROOT, "models", "face_detector_mnv3.onnx"))
    args = ap.parse_args()
    net = cv2.dnn.readNetFromONNX(args.model)
    with open(os.path.join(args.data, "labels.csv")) as f:
        rows = sorted(list(csv.reader(f))[1:], key=lambda r: r[0])
    found = []  # (fold, |yaw| bin, dy, width ratio)
    for i, r in enumerate(rows):
        angles = [float(v) for v in r[1:4]]
        if max(abs(a) for a in angles) > 99:
            continue
        pts = np.array(r[4:], np.float32).reshape(68, 3)[:, :2]
        (x0, y0), (x1, y1) = pts.min(0), pts.max(0)
        gray = cv2.imread(os.path.join(args.data, r[0] + ".jpg"), cv2.IMREAD_GRAYSCALE)
        for cx, cy, s in squares(net, gray):
            if x0 <= cx <= x1 and y0 <= cy <= y1 and s > 1:
                yaw = abs(angles[0])
                b = 0 if yaw < 30 else 1 if yaw < 60 else 2
                found.append((i % 2, b, (0.5 * (y0 + y1) - cy) / s, (x1 - x0) / s))
                break
    found = np.array(found)
    print("set        faces  dy     width")
    for name, sel in [("fold 0", found[:, 0] == 0), ("fold 1", found[:, 0] == 1), ("all", found[:, 0] >= 0)]:
        part = found[sel]
        print(f"{name:9s} {len(part):6d}  {np.median(part[:, 2]):.3f}  {np.median(part[:, 3]):.3f}")
    for b, label in enumerate(["|yaw| 0-30", "|yaw| 30-60", "|yaw| 60-99"]):
        part = found[found[:, 1] == b]
        print(f"{label:11s}{len(part):5d}  {np.median(part[:, 2]):.3f}  {np.median(part[:, 3]):.3f}")


if __name__ == "__main__":
    main()
