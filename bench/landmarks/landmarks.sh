#!/bin/sh
# Reprints the landmark stage's figures of docs/landmarks.md: accuracy (NME) on
# the 224 LFPW test faces with facetrack's own detector in the loop, and the
# single-core times of the regression and the detector; then the same faces
# through `facetrack landmarks` + `facetrack eval-landmarks` (the CLI contract
# the peer comparison uses), with the CED curve.
# usage: bench/landmarks/landmarks.sh [BUILD_DIR] [MODEL]   (default: build, the bundled model)
set -e
BUILD=${1:-build}
MODEL=${2:-models/landmarks68.ftlm}
TEST=../shared/data/faces300w/test
OUT="$BUILD/landmarks_pred"
echo "\$ facetrack bench-landmarks --data $TEST --model $MODEL --repeat 5"
"$BUILD/tools/facetrack" bench-landmarks --data "$TEST" --model "$MODEL" --repeat 5
rm -rf "$OUT"
echo "\$ facetrack landmarks --model $MODEL --out $OUT $TEST"
"$BUILD/tools/facetrack" landmarks --model "$MODEL" --out "$OUT" "$TEST" 2>&1 | tail -1
echo "\$ facetrack eval-landmarks --pred $OUT --gt $TEST --plot $BUILD/landmarks_ced.png"
"$BUILD/tools/facetrack" eval-landmarks --pred "$OUT" --gt "$TEST" --plot "$BUILD/landmarks_ced.png"
