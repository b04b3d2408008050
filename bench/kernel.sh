#!/bin/sh
# Reprints the 3D kernel's verification figures of docs/kernel.md.
# usage: bench/kernel.sh [BUILD_DIR]   (default: build)
set -e
BUILD=${1:-build}
"$BUILD/tools/facetrack" kernel-eval --seed 1
"$BUILD/tools/facetrack" kernel-eval --faces ../shared/data/faces300w/test --poses "$BUILD/kernel_300w_poses.csv"
echo "per-face poses: $BUILD/kernel_300w_poses.csv"
