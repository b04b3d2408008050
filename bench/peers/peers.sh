#!/usr/bin/env bash
# The side-by-side peer benchmark (issue 3): facetrack vs dlib, OpenCV FacemarkLBF and
# FacemarkKazemi (trained here on the same faces), OpenSeeFace and MediaPipe, on the
# same test faces and video frames in one run, one thread each. Writes docs/peers.md
# and docs/peers_ced.png.
#   bench/peers/peers.sh [BUILD_DIR]      BUILD_DIR holds tools/facetrack (default: build)
# PEERS_BUILD (default build-peers) keeps the peer tool, the trained peer models and
# the raw results, outside git. PEERS_NO_TRAIN=1 skips training missing Facemark models;
# PEERS_PICK=largest|centre: which of several detections every peer keeps (default largest);
# PEERS_FRAMES=N: only the first N frames of each video.
set -euo pipefail
cd "$(dirname "$0")/../.."
build="${1:-build}"
peers_build="${PEERS_BUILD:-build-peers}"

scripts/install-bench-deps.sh "$peers_build/models"
cmake -S bench/peers -B "$peers_build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DFACETRACK_BUILD="$(cd "$build" && pwd)" > /dev/null
cmake --build "$peers_build" > /dev/null
if [ "${PEERS_NO_TRAIN:-0}" != "1" ]; then bash bench/peers/train.sh "$peers_build"; fi

# One thread for every peer, so the ratios compare algorithms and not core counts.
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 OPENCV_FOR_THREADS_NUM=1
settings="$(env | grep '^PEERS_' | sort | tr '\n' ' ' || true)"
python3 bench/peers/run_peers.py --build "$build" --peers-build "$peers_build" \
  --command "${settings}bench/peers/peers.sh $build" --pick "${PEERS_PICK:-largest}" ${PEERS_FRAMES:+--frames "$PEERS_FRAMES"}
