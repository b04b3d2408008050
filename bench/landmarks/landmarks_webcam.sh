#!/bin/sh
# The landmark figures on webcam-like copies of the 224 LFPW test faces
# (bench/landmarks/degrade_faces.py: reduced to 64 px between the outer eye corners, then
# blur, contrast, tone curve, noise and JPEG), for each model given, with
# facetrack's own detector in the loop (detection mode, the confidence test on),
# as bench/landmarks/landmarks.sh measures the photos.
# usage: bench/landmarks/landmarks_webcam.sh [BUILD_DIR] MODEL...
set -e
BUILD=${1:-build}
shift
TEST=../shared/data/faces300w/test
WEBCAM="$BUILD/test_webcam"
if [ ! -d "$WEBCAM" ]; then python3 bench/landmarks/degrade_faces.py "$TEST" "$WEBCAM"; fi
for MODEL in "$@"; do
  OUT="$BUILD/landmarks_webcam_pred_$(basename "$MODEL" .ftlm)"
  rm -rf "$OUT"
  echo "\$ facetrack landmarks --model $MODEL --out $OUT $WEBCAM"
  "$BUILD/tools/facetrack" landmarks --model "$MODEL" --out "$OUT" "$WEBCAM" 2>&1 | tail -1
  echo "\$ facetrack eval-landmarks --pred $OUT --gt $WEBCAM"
  "$BUILD/tools/facetrack" eval-landmarks --pred "$OUT" --gt "$WEBCAM"
done
