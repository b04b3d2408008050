#!/usr/bin/env python3
"""Weighted means of detection mode's two views, from their predictions.

usage: bench/landmarks/landmarks_view_weights.py GT_DIR ONE_VIEW_DIR BOTH_VIEWS_DIR

ONE_VIEW_DIR holds `facetrack landmarks --mirror 0` predictions (the first
view), BOTH_VIEWS_DIR `--mirror 1` ones (the equal mean of the first and the
mirrored view), for the same faces of GT_DIR. The mirrored view is recovered as
twice the mean minus the first; for each weight w of the first view the script
prints the mean NME of w * first + (1 - w) * mirrored and its paired difference
to the equal mean (w = 0.5), on all faces and on the even and odd halves by name.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from landmarks_paired import nme, read_pts  # noqa: E402


def main() -> int:
    if len(sys.argv) != 4:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    gt, one, both = (Path(a) for a in sys.argv[1:])
    names = sorted(p.name for p in gt.glob("*.pts") if (one / p.name).is_file() and (both / p.name).is_file())
    if not names:
        print("no face is predicted in both directories", file=sys.stderr)
        return 1
    truth = [read_pts(gt / n) for n in names]
    first = [read_pts(one / n) for n in names]
    mirrored = [2 * read_pts(both / n) - f for n, f in zip(names, first)]

    def errors(w: float) -> np.ndarray:
        return np.array([nme(w * f + (1 - w) * m, t) for f, m, t in zip(first, mirrored, truth)])

    equal = errors(0.5)
    print(f"faces {len(names)}; paired differences to the equal mean, in NME points")
    print("w_first  mean NME  paired          even half  odd half")
    for w in np.arange(0.0, 1.0001, 0.1):
        d = 100 * (errors(w) - equal)
        print(f"{w:7.1f}  {100 * errors(w).mean():7.3f}%  {d.mean():+.3f} +- {d.std() / np.sqrt(len(d)):.3f}"
              f"  {d[0::2].mean():+9.3f}  {d[1::2].mean():+8.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
