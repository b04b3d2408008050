#!/usr/bin/env python3
"""Real faces turned only in the image plane (docs/kernel.md, "Real faces").

Each face's annotated 68 points (300-W .pts) are turned about the image centre by a
sweep that holds 0 degrees for 1 s, then goes 0 -> +25 -> -25 -> 0 degrees over 4 s
(30 fps), and the sequence goes through `facetrack fit` (the C ABI's
ft_push_landmarks). The head does not move in 3D, so the fitted rotation R(t) should be
Rz_image(applied) * R(0): the error per frame is the geodesic angle between R(t) and
that, over the frames after the first second (the fitted rotation of the still start is
the reference, so the face's own pose does not count). Also the pitch of the still
start (how far a near-frontal photo reads from level is in eval-pose, not here).
usage: bench/kernel/inplane_sweep.py --build build --faces DIR [--every N] [--offset J]
                                    [--registration-frames N]   (fit's; default the library's)
                                    [--still-walk]   (also each face held still 2 s: how far
                                                      its pitch moves, frames 10 -> 30 -> 60)"""
import argparse
import csv
import glob
import math
import os
import subprocess
import tempfile

import numpy as np

FPS = 30


def read_pts(path):
    lines = open(path).read().split("{")[1].split("}")[0].split()
    return np.array(lines, float).reshape(-1, 2) - 1.0


def applied_angles():
    still = [0.0] * FPS
    t = np.arange(4 * FPS) / FPS
    sweep = 25.0 * np.sin(2 * math.pi * t / 4.0)  # 0 -> 25 -> -25 -> 0
    return np.array(still + list(sweep))


def rot_z(deg):
    a = math.radians(deg)
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


def head_rotation(yaw, pitch, roll):
    """facetrack.h: R = R0 Ry(yaw) Rx(-pitch) Rz(roll), R0 = diag(1, -1, -1) (camera frame)."""
    y, p, r = (math.radians(v) for v in (yaw, pitch, roll))
    ry = np.array([[math.cos(y), 0, math.sin(y)], [0, 1, 0], [-math.sin(y), 0, math.cos(y)]])
    rx = np.array([[1, 0, 0], [0, math.cos(-p), -math.sin(-p)], [0, math.sin(-p), math.cos(-p)]])
    rz = np.array([[math.cos(r), -math.sin(r), 0], [math.sin(r), math.cos(r), 0], [0, 0, 1]])
    return np.diag([1.0, -1.0, -1.0]) @ ry @ rx @ rz


def geodesic(a, b):
    c = (np.trace(a.T @ b) - 1.0) / 2.0
    return math.degrees(math.acos(max(-1.0, min(1.0, c))))


def fit_sequence(ft, pts, width, height, tmp, angles, fit_args=()):
    """The points turned by `angles` (one per frame, degrees) through `facetrack fit`: its rows."""
    centre = np.array([(width - 1) / 2.0, (height - 1) / 2.0])
    lm = os.path.join(tmp, "lm.csv")
    with open(lm, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["frame", "timestamp_us"] + [f"{a}{i}" for i in range(68) for a in "xy"])
        for k, deg in enumerate(angles):
            # Image coordinates (y down): a turn by +deg in the camera frame (z forward).
            a = math.radians(deg)
            r = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
            p = (pts - centre) @ r.T + centre
            w.writerow([k + 1, 1000000 + k * 33333] + [f"{v:.3f}" for v in p.reshape(-1)])
    states = os.path.join(tmp, "states.csv")
    subprocess.run([ft, "fit", "--in", lm, "--out", states, "--width", str(width), "--height", str(height),
                    *fit_args],
                   check=True, stderr=subprocess.DEVNULL)
    return list(csv.DictReader(open(states)))


def run_face(ft, pts, width, height, tmp, fit_args=()):
    angles = applied_angles()
    rows = fit_sequence(ft, pts, width, height, tmp, angles, fit_args)
    rot = [head_rotation(float(r["yaw"]), float(r["pitch"]), float(r["roll"])) for r in rows]
    ref = rot[FPS - 1]
    errors = [geodesic(rot[k], rot_z(angles[k]) @ ref) for k in range(FPS, len(rows))]
    tracked = all(r["tracking"] == "2" for r in rows)
    return float(np.mean(errors)), float(np.max(errors)), float(rows[FPS - 1]["pitch"]), tracked


def still_walk(ft, pts, width, height, tmp, fit_args=()):
    """How far a still face's pitch moves from frame 10 to 30 and from 30 to 60 (degrees)."""
    rows = fit_sequence(ft, pts, width, height, tmp, [0.0] * (2 * FPS), fit_args)
    pitch = [float(r["pitch"]) for r in rows]
    return abs(pitch[FPS - 1] - pitch[9]), abs(pitch[2 * FPS - 1] - pitch[FPS - 1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--faces", required=True)
    ap.add_argument("--every", type=int, default=1)
    ap.add_argument("--offset", type=int, default=0)
    ap.add_argument("--registration-frames", type=int)
    ap.add_argument("--still-walk", action="store_true",
                    help="also show each face still for 2 s and report how far its pitch walks")
    args = ap.parse_args()
    ft = os.path.join(args.build, "tools", "facetrack")
    import cv2
    paths = sorted(glob.glob(os.path.join(args.faces, "*.pts")))[args.offset::args.every]
    means, maxes, pitches, walks, lost = [], [], [], [], 0
    with tempfile.TemporaryDirectory() as tmp:
        for p in paths:
            stem = p[:-4]
            img = next((stem + e for e in (".jpg", ".png") if os.path.exists(stem + e)), None)
            h, w = cv2.imread(img, cv2.IMREAD_GRAYSCALE).shape
            fit_args = () if args.registration_frames is None else ("--registration-frames", str(args.registration_frames))
            pts = read_pts(p)
            m, mx, pitch, tracked = run_face(ft, pts, w, h, tmp, fit_args)
            means.append(m)
            maxes.append(mx)
            pitches.append(pitch)
            lost += 0 if tracked else 1
            if args.still_walk:
                walks.append(still_walk(ft, pts, w, h, tmp, fit_args))
    means = np.array(means)
    print(f"in-plane sweep +-25 deg on {len(paths)} faces of {args.faces} (every {args.every}, offset {args.offset}): "
          f"geodesic error mean {means.mean():.3f} deg (median face {np.median(means):.3f}, worst face "
          f"{means.max():.3f}, worst frame {max(maxes):.3f}); faces with a lost frame {lost}; still-start pitch "
          f"median {np.median(pitches):+.1f}, faces beyond +-20: {int(np.sum(np.abs(pitches) > 20))}")
    if walks:
        walks = np.array(walks)
        print(f"still face, pitch walk |p(30) - p(10)| median {np.median(walks[:, 0]):.2f} deg (worst "
              f"{walks[:, 0].max():.2f}), |p(60) - p(30)| median {np.median(walks[:, 1]):.2f} (worst "
              f"{walks[:, 1].max():.2f}) (frames 1-based)")


if __name__ == "__main__":
    main()
