#!/usr/bin/env python3
"""Copies a few labelled ZJU frames into tests/data for the eye closure tests.

usage: bench/eyes/extract_test_frames.py [--zju DIR] [--out tests/data]

For each clip below: the first labelled frame outside any blink (both eyes
open) and the first frame with both eyes labelled fully closed, as 8-bit gray
PNG (zju_CLIP_open.png, zju_CLIP_shut.png), decoded through the clip's frame
map (../shared/data/README.md). Prints the tag frames it took.
"""
import argparse
import csv
from pathlib import Path

import cv2

ROOT = Path(__file__).resolve().parents[2]
CLIPS = ("000001M_FNN", "000004M_UNN", "000006M_FBN")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--zju", default=str(ROOT.parent / "shared/data/zju"))
    ap.add_argument("--out", default=str(ROOT / "tests/data"))
    args = ap.parse_args()
    zju, out = Path(args.zju), Path(args.out)
    for clip in CLIPS:
        with open(zju / f"{clip}.frames.csv", newline="") as f:
            decoded = {int(r["tag_frame"]): int(r["decoded_index"]) for r in csv.DictReader(f)}
        with open(zju / f"{clip}.labels.csv", newline="") as f:
            labels = list(csv.DictReader(f))
        open_tag = next(int(r["frame"]) for r in labels[10:] if r["blink_id"] == "-1")
        shut_tag = next(int(r["frame"]) for r in labels if r["left_closed"] == "1" and r["right_closed"] == "1")
        cap = cv2.VideoCapture(str(zju / f"{clip}.avi"))
        frames = []
        while True:
            ok, frame = cap.read()
            if not ok:
                break
            frames.append(frame)
        for name, tag in (("open", open_tag), ("shut", shut_tag)):
            gray = cv2.cvtColor(frames[decoded[tag]], cv2.COLOR_BGR2GRAY)
            cv2.imwrite(str(out / f"zju_{clip}_{name}.png"), gray)
        print(f"{clip}: open = tag frame {open_tag}, shut = tag frame {shut_tag}")


if __name__ == "__main__":
    main()
