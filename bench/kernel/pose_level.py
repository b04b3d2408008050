#!/usr/bin/env python3
"""The level reference learned from an eval-pose CSV of training faces (bench/kernel/pose_cv.txt).

fade none (K1): the mean pitch error of the found |yaw| <= 30 faces;
fade cos2 (K3): the least-squares b of pitch_err = b cos^2(yaw_est) over all found faces;
--gain (with cos2; seventh round, G): b and k of pitch_err = b cos^2(yaw_est) + k cos^2(yaw_est) pitch_est.

usage: python3 bench/kernel/pose_level.py CSV none|cos2 [--gain]   (prints "b" or "b k")
"""
import csv
import math
import sys

import numpy as np


def main():
    path, fade = sys.argv[1], sys.argv[2]
    rows = [r for r in csv.DictReader(open(path)) if r['found'] == '1']
    if fade == 'none':
        e = [float(r['pitch_err']) for r in rows if abs(float(r['yaw_true'])) <= 30]
        print('%.3f' % (sum(e) / len(e)))
        return
    c = np.array([math.cos(math.radians(float(r['yaw_est']))) ** 2 for r in rows])
    e = np.array([float(r['pitch_err']) for r in rows])
    if '--gain' in sys.argv[3:]:
        p = np.array([float(r['pitch_est']) for r in rows])
        b, k = np.linalg.lstsq(np.stack([c, c * p], 1), e, rcond=None)[0]
        print('%.3f %.4f' % (b, k))
    else:
        print('%.3f' % (float(c @ e) / float(c @ c)))


if __name__ == '__main__':
    main()
