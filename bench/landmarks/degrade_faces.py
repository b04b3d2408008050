#!/usr/bin/env python3
"""Webcam-like copies of annotated faces, to measure landmarks on webcam frames.

usage: bench/landmarks/degrade_faces.py SRC_DIR OUT_DIR [--iod PX] [--seed S]

For every NAME.pts of SRC_DIR with its image (NAME.jpg or .png, links followed),
writes OUT_DIR/NAME.png and OUT_DIR/NAME.pts: the image reduced (area averaging)
so the outer eye corners are at most PX apart (default 64: a face about 70 cm
before a 640x480 webcam), then given a webcam's look, drawn per face from a
stream seeded by the name: focus blur (Gaussian, sigma 0.5-1.2 px), a lower
contrast (0.6-0.9) and an exposure shift (-20..20 levels), a tone curve (gamma
0.7-1.4), sensor noise (sigma 2-5 levels) and MJPEG compression (quality
40-80); the .pts follows the reduction. The ranges are those of common webcams
in indoor light, narrower than the trainer's jitter (train --photometric), and
the code is this script's own (OpenCV's Python module and numpy), so a model is
not measured on its own training transform. Faces already smaller keep their
size. Deterministic: the same input gives the same files.
"""
import argparse
import hashlib
import sys
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "peers"))
from peers_lib import read_pts, write_pts  # noqa: E402  (0-based points; the files are 1-based)


def image_of(pts: Path):
    for ext in (".jpg", ".png", ".jpeg"):
        candidate = pts.with_suffix(ext)
        if candidate.exists():
            return candidate
    return None


def webcam_look(gray: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    sigma = rng.uniform(0.5, 1.2)
    out = cv2.GaussianBlur(gray, (0, 0), sigma, borderType=cv2.BORDER_REPLICATE).astype(np.float64)
    mean = out.mean()
    out = mean + rng.uniform(0.6, 0.9) * (out - mean) + rng.uniform(-20, 20)
    out = 255.0 * (np.clip(out, 0, 255) / 255.0) ** rng.uniform(0.7, 1.4)
    out = out + rng.normal(0.0, rng.uniform(2.0, 5.0), out.shape)
    out = np.clip(np.rint(out), 0, 255).astype(np.uint8)
    ok, jpeg = cv2.imencode(".jpg", out, [cv2.IMWRITE_JPEG_QUALITY, int(rng.integers(40, 81))])
    if not ok:
        raise RuntimeError("JPEG encoding failed")
    return cv2.imdecode(jpeg, cv2.IMREAD_GRAYSCALE)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("src", type=Path)
    ap.add_argument("out", type=Path)
    ap.add_argument("--iod", type=float, default=64.0)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    written = 0
    for pts in sorted(args.src.glob("*.pts")):
        image = image_of(pts)
        if image is None:
            print(f"degrade_faces: {pts.name}: no image, skipped", file=sys.stderr)
            continue
        gray = cv2.imread(str(image.resolve()), cv2.IMREAD_GRAYSCALE)
        if gray is None:
            print(f"degrade_faces: {image.name}: unreadable, skipped", file=sys.stderr)
            continue
        truth = read_pts(pts)
        iod = float(np.linalg.norm(truth[36] - truth[45]))
        k = min(1.0, args.iod / iod) if iod > 0 else 1.0
        if k < 1.0:
            size = (max(1, round(gray.shape[1] * k)), max(1, round(gray.shape[0] * k)))
            kx, ky = size[0] / gray.shape[1], size[1] / gray.shape[0]
            gray = cv2.resize(gray, size, interpolation=cv2.INTER_AREA)
            # Area averaging maps pixel centres as x' = (x + 0.5) k - 0.5 (0-based).
            truth = np.column_stack([(truth[:, 0] + 0.5) * kx - 0.5, (truth[:, 1] + 0.5) * ky - 0.5])
        digest = hashlib.sha256(f"{args.seed}:{pts.stem}".encode()).digest()
        rng = np.random.default_rng(int.from_bytes(digest[:8], "little"))
        cv2.imwrite(str(args.out / (pts.stem + ".png")), webcam_look(gray, rng))
        write_pts(args.out / pts.name, truth)
        written += 1
    print(f"{written} webcam-like faces written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
