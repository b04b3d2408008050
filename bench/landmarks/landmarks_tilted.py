#!/usr/bin/env python3
"""What detection mode's tilted search adds: faces found, and their errors.

usage: bench/landmarks/landmarks_tilted.py GT_DIR UPRIGHT_DIR TILTED_DIR [UPRIGHT_DIR TILTED_DIR ...]

Each pair of prediction directories holds `facetrack landmarks` output for the
same images with --tilted 0 and --tilted 1. Prints how many faces each found,
whether the faces found upright got the same landmarks (they must: the tilted
search runs only when no upright box gives an accepted fit), and the NME of
the faces found only by the tilted search against the annotation in GT_DIR.
"""
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from landmarks_paired import nme, read_pts  # noqa: E402


def main():
    if len(sys.argv) < 4 or len(sys.argv) % 2:
        sys.exit(__doc__)
    gt = Path(sys.argv[1])
    upright_count = tilted_count = same = changed = 0
    upright_errors, new = [], []
    for a, b in zip(sys.argv[2::2], sys.argv[3::2]):
        up = {p.stem for p in Path(a).glob("*.pts")}
        tilt = {p.stem for p in Path(b).glob("*.pts")}
        upright_count += len(up)
        tilted_count += len(tilt)
        for n in sorted(up):
            if n not in tilt or (Path(a) / f"{n}.pts").read_text() != (Path(b) / f"{n}.pts").read_text():
                changed += 1
            else:
                same += 1
            upright_errors.append(nme(read_pts(Path(a) / f"{n}.pts"), read_pts(gt / f"{n}.pts")))
        for n in sorted(tilt - up):
            new.append((n, nme(read_pts(Path(b) / f"{n}.pts"), read_pts(gt / f"{n}.pts"))))
    print(f"faces found: {upright_count} upright only, {tilted_count} with the tilted search")
    print(f"faces found upright: {same} with the same landmarks, {changed} changed or lost; "
          f"their mean NME {100 * np.mean(upright_errors):.2f}%")
    if new:
        e = np.array([x for _, x in new])
        print(f"found only by the tilted search: {len(new)}, mean NME {100 * e.mean():.2f}%, median "
              f"{100 * np.median(e):.2f}%, over 0.08: {(e > 0.08).sum()}, over 0.15: {(e > 0.15).sum()}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
