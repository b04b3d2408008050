#!/usr/bin/env python3
"""dlib's predictor against facetrack's landmark regression, in interleaved rounds.

usage: bench/peers/dlib_ratio_rounds.py [--build BUILD_DIR] [--rounds N] [--repeat K]

The peer benchmark (bench/peers/peers.sh) times dlib and facetrack once each, minutes
apart in one run, and this machine has faster and slower phases: dlib's
predictor measured 0.88-1.69 ms across such runs. Here each round times both,
back to back, on the same 224 test faces: dlib's 68-point predictor from its
HOG detector's box (the box found once, before the rounds), then facetrack's
`bench-landmarks` timing lines (one cascade from the box, detection mode,
tracking mode). Each figure is the median over the faces of the median of K
calls (CPU time of the calling thread, as in the peer benchmark). Every round
prints both and their ratios, so the spread of the ratio, not of either time,
says how often a "4x faster" holds. Times only: no accuracy figure is printed.
"""
import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench" / "peers"))
import peers_lib as pl  # noqa: E402
from run_peers import facetrack_speed  # noqa: E402  (the peer benchmark's reading of bench-landmarks)

TEST = ROOT.parent / "shared" / "data" / "faces300w" / "test"
# facetrack_speed's keys for the three timing lines, and how rounds name them.
FACETRACK_TIMES = (("cascade", "model_ms_median"), ("detection", "detection_ms_median"),
                   ("tracking", "track_ms_median"))


def dlib_inputs(peer):
    """(gray image, HOG box) of every test face the HOG detector finds."""
    import cv2
    inputs = []
    for img in sorted(TEST.glob("*.png")) + sorted(TEST.glob("*.jpg")):
        gray = cv2.imread(str(img), cv2.IMREAD_GRAYSCALE)
        box = peer.detect(gray, None)
        if box is not None:
            inputs.append((gray, box))
    return inputs


def dlib_ms(peer, inputs, repeat):
    return float(np.median([np.median([peer.fit(gray, None, box)[1] for _ in range(repeat)])
                            for gray, box in inputs]))


def facetrack_ms(exe: Path, repeat: int) -> dict:
    speed = facetrack_speed(exe, TEST, repeat)
    return {name: speed[key] for name, key in FACETRACK_TIMES if key in speed}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    exe = ROOT / args.build / "tools" / "facetrack"
    if not exe.exists():
        print(f"bench/peers/dlib_ratio_rounds.py: {exe} not built", file=sys.stderr)
        return 1
    peer = pl.DlibPeer()
    inputs = dlib_inputs(peer)
    print(f"# {len(inputs)} test faces with a HOG box; median CPU ms per face (median of {args.repeat} calls); "
          "ratio = dlib's time / facetrack's")
    ratios = {name: [] for name, _ in FACETRACK_TIMES}
    for r in range(1, args.rounds + 1):
        d = dlib_ms(peer, inputs, args.repeat)
        ft = facetrack_ms(exe, args.repeat)
        parts = []
        for key, _ in FACETRACK_TIMES:
            if key in ft:
                ratios[key].append(d / ft[key])
                parts.append(f"{key} {ft[key]:.3f} ({d / ft[key]:.2f}x)")
        print(f"round {r}: dlib {d:.3f}  facetrack " + "  ".join(parts), flush=True)
    for key, values in ratios.items():
        if values:
            print(f"{key}: ratio {min(values):.2f}-{max(values):.2f}x over {len(values)} rounds, "
                  f"{sum(v >= 4.0 for v in values)} of them >= 4x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
