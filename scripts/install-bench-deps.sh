#!/usr/bin/env bash
# Installs what the peer benchmarks (bench/peers/peers.sh) need: Debian's dlib model and
# the PyPI packages of the peers. Idempotent. Called by `make bench`, not by `make test`.
set -euo pipefail

# dlib-bin: dlib's Python module (HOG detector + shape predictor); onnxruntime runs
# OpenSeeFace; ai-edge-litert runs MediaPipe's face_landmark.tflite; opencv-python-headless
# decodes images and videos for the Python peers (and runs the CNN detector in
# bench/detect); matplotlib draws the CED plot; onnx rewrites OpenSeeFace's detector
# for OpenCV (scripts/convert-face-detector.py).
PIP_PACKAGES=(dlib-bin onnxruntime onnx ai-edge-litert opencv-python-headless matplotlib numpy)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

# Debian's libdlib-data: dlib's 68-point shape predictor (300-W, research-only terms).
if ! dpkg-query -W -f='${Status}' libdlib-data 2>/dev/null | grep -q "install ok installed"; then
  echo "install-bench-deps: installing libdlib-data"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends libdlib-data
fi

if ! python3 -c "import dlib, onnxruntime, onnx, ai_edge_litert, cv2, matplotlib, numpy" 2>/dev/null; then
  echo "install-bench-deps: adding ${PIP_PACKAGES[*]} to $(command -v python3)"
  python3 -m pip install --quiet "${PIP_PACKAGES[@]}"
fi

# MediaPipe's face mesh model ships inside the mediapipe 0.10.14 wheel (newer wheels
# carry no .tflite). Only that one file is needed: fetch the wheel without its
# dependencies through pip and unpack the model next to the other peer models.
models="${1:-build-peers/models}"
mkdir -p "$models"
if [ ! -s "$models/face_landmark.tflite" ]; then
  wheels="$(mktemp -d)"
  python3 -m pip download --quiet --no-deps --only-binary=:all: \
    --python-version 3.11 --platform manylinux_2_17_x86_64 -d "$wheels" mediapipe==0.10.14
  python3 - "$wheels" "$models" <<'PY'
import glob, sys, zipfile
wheel = glob.glob(sys.argv[1] + "/mediapipe-0.10.14-*.whl")[0]
with zipfile.ZipFile(wheel) as z:
    data = z.read("mediapipe/modules/face_landmark/face_landmark.tflite")
open(sys.argv[2] + "/face_landmark.tflite", "wb").write(data)
PY
  rm -rf "$wheels"
fi
echo "install-bench-deps: done"
