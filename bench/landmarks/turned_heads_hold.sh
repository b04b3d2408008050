#!/usr/bin/env bash
# Keeping a tracked face (turned_heads.txt, fifth round): each fold's held-out faces found by
# `facetrack landmarks`, then tracked 10 frames on the same photo and 10 on a face-free image.
# usage: bench/landmarks/turned_heads_hold.sh BUILD_DIR WORK_DIR "LANDMARKS_ARGS" [KEEP [REFIT]]
#   WORK_DIR is a turned_heads_cv.sh work folder (its foldJ.ftlm, dev_foldJ, background; the face-free
#   images are its background crops less bench/detect/background_crops_with_faces.txt);
#   KEEP: the tracking-mode least confidence (default: the tracker's, 0.6 x min_confidence);
#   REFIT 0|1: the detection-mode refit of a refused tracking fit (default 1, the tracker's).
#   FRONTAL=PREFIX: fold J's frontal model is PREFIXJ.ftlm (turned_heads.txt, thirteenth round).
#   NEAR=PREFIX: fold J's near-profile model is PREFIXJ.ftlm (--near-profile-model; forty-second round).
set -euo pipefail
BUILD=${1:?BUILD_DIR}; WORK=${2:?WORK_DIR}; ARGS=${3:?LANDMARKS_ARGS}
keep=""; [ -n "${4:-}" ] && keep="--keep-confidence $4"
HERE=$(cd "$(dirname "$0")" && pwd)
# The face-free images: the background crops without those seen to show a face.
FREE="$WORK/face_free"
if [ ! -d "$FREE" ]; then
  mkdir -p "$FREE"
  for f in "$WORK"/background/*.png; do
    grep -qx "$(basename "$f" .png)" "$HERE/../detect/background_crops_with_faces.txt" || ln -s "$f" "$FREE/"
  done
fi
for j in 0 1; do
  models=""; [ -n "${FRONTAL:-}" ] && models="--model ${FRONTAL}$j.ftlm"
  [ -n "${NEAR:-}" ] && models="$models --near-profile-model ${NEAR}$j.ftlm"
  # shellcheck disable=SC2086
  "$BUILD/tools/facetrack" landmarks --out "$WORK/hold_out$j" --profile-model "$WORK/fold$j.ftlm" $models $ARGS --hold 10 \
    --refit "${5:-1}" $keep --lose-on "$FREE" "$WORK/dev_fold$j" 2>&1 | grep "^held\|kept" | sed "s/^/fold $j: /"
done
