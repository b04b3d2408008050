#!/usr/bin/env bash
# What the CNN boxes' rolled starts (landmarks --cnn-roll, turned_heads.txt fourteenth round) cost:
# `facetrack landmarks` over the images of DIR with --cnn-roll 0 and with --cnn-roll DEG, rounds
# interleaved (0, DEG, 0, DEG, ...) so both see the same machine load; prints each run's CPU seconds
# (user + system, /usr/bin/time) and the difference per image, the median over rounds. On face-free
# images every CNN box is refused, so each gets the rolled fits: the worst case per frame.
# usage: bench/detect/cnn_roll_cost.sh BUILD_DIR DIR [DEG [ROUNDS]] (default 30, 3)
set -euo pipefail
BUILD=${1:?BUILD_DIR}; DIR=${2:?DIR}; DEG=${3:-30}; ROUNDS=${4:-3}
FT="$BUILD/tools/facetrack"
ARGS="--profile-from 30 --frontal-below 20 --cnn 1 --haar-profile 0 --profile-contest 0 --cnn-refine 0 --cnn-refine-confirm 0"
images=$(find "$DIR" -maxdepth 1 \( -name '*.jpg' -o -name '*.png' \) | wc -l)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cpu_seconds() {  # the CPU seconds of one run with --cnn-roll $1
  # shellcheck disable=SC2086
  /usr/bin/time -f "%U %S" -o "$out/time" "$FT" landmarks --out "$out/pred" $ARGS --cnn-roll "$1" "$DIR" > /dev/null 2>&1
  awk '{print $1 + $2}' "$out/time"
}
deltas=""
for r in $(seq 1 "$ROUNDS"); do
  a=$(cpu_seconds 0); b=$(cpu_seconds "$DEG")
  d=$(awk -v a="$a" -v b="$b" -v n="$images" 'BEGIN { printf "%.2f", 1000 * (b - a) / n }')
  echo "round $r: --cnn-roll 0 ${a} s, --cnn-roll $DEG ${b} s over $images images: ${d} ms per image more"
  deltas="$deltas $d"
done
echo "$deltas" | tr ' ' '\n' | grep . | sort -g | awk '{v[NR] = $1} END { printf "median added CPU per image: %.2f ms\n", v[int((NR + 1) / 2)] }'
