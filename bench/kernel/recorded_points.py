#!/usr/bin/env python3
"""A landmark-stage recording (eval-pose --record-landmarks DIR: NAME.lmk) as 300-W NAME.pts files,
for `facetrack learn-geometry --pts-dir` (bench/kernel/pose_cv.txt, twenty-fourth round on).

Each face's last frame with a face is written (one-based pixels), for the faces labelled
|yaw| <= MAX_YAW (labels.csv of DEV); with OTHERS = hand the other faces get their hand-annotated
DEV/NAME.pts, with none they get no file (learn-geometry then gives them no 2D points).

usage: python3 bench/kernel/recorded_points.py REC OUT DEV [MAX_YAW [none|hand]]
"""
import csv
import os
import shutil
import sys


def main():
    rec, out, dev = sys.argv[1:4]
    max_yaw = float(sys.argv[4]) if len(sys.argv) > 4 else 999.0
    others = sys.argv[5] if len(sys.argv) > 5 else 'none'
    yaw = {r['name']: abs(float(r['yaw_deg'])) for r in csv.DictReader(open(os.path.join(dev, 'labels.csv')))}
    os.makedirs(out, exist_ok=True)
    for name in sorted(os.listdir(rec)):
        if not name.endswith('.lmk'):
            continue
        face = name[:-4]
        if yaw.get(face, 999.0) > max_yaw:
            if others == 'hand' and os.path.exists(os.path.join(dev, face + '.pts')):
                shutil.copy(os.path.join(dev, face + '.pts'), out)
            continue
        # a frame line starts with 1 (a face) or 2 (another person than the last frame's); 0 is no face
        found = [line.split() for line in open(os.path.join(rec, name)) if line[:2] in ('1 ', '2 ')]
        if not found:
            continue
        v = found[-1][1:]
        pts = ['%s %s' % (float(v[3 * i]) + 1.0, float(v[3 * i + 1]) + 1.0) for i in range(68)]
        with open(os.path.join(out, face + '.pts'), 'w') as f:
            f.write('version: 1\nn_points: 68\n{\n' + '\n'.join(pts) + '\n}\n')


if __name__ == '__main__':
    main()
