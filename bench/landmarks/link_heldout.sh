#!/usr/bin/env bash
# Links the faces `facetrack train --holdout-every EVERY --holdout-offset OFFSET`
# holds out (the annotated faces sorted by name, index % EVERY == OFFSET) into
# OUT_DIR: image and .pts, as absolute symbolic links. Shared by
# bench/landmarks/landmarks_sweep.sh and bench/landmarks/landmarks_cv.sh.
#   bench/landmarks/link_heldout.sh TRAIN_DIR OUT_DIR [OFFSET] [EVERY]   (defaults 0, 10)
set -euo pipefail
export LC_ALL=C  # name order as the trainer sorts (bytes)
data="$(cd "$1" && pwd)"
out="$2"
offset="${3:-0}"
every="${4:-10}"
rm -rf "$out" && mkdir -p "$out"
i=0
for pts in $(ls "$data"/*.pts | sort); do
  name=$(basename "$pts" .pts)
  if [ -e "$data/$name.jpg" ]; then img="$data/$name.jpg"; elif [ -e "$data/$name.png" ]; then img="$data/$name.png"; else continue; fi
  if [ $((i % every)) -eq "$offset" ]; then ln -s "$img" "$pts" "$out/"; fi
  i=$((i + 1))
done
