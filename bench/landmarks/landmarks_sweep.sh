#!/usr/bin/env bash
# Trains one landmark model per line of a config file and compares them on the
# trainer's held-out faces (every 10th training face by name, never trained on),
# paired, with and without the mirrored view, as they are and reduced to webcam
# size (bench/landmarks/landmarks_small_faces.py). Never looks at the test set: this is
# how the shipped settings are chosen (docs/landmarks.md, "What was tried").
#   bench/landmarks/landmarks_sweep.sh [CONFIGS] [BUILD_DIR] [OUT_DIR]
# CONFIGS: lines "NAME train-options..." (default bench/landmarks/landmarks_sweep.txt); the
# first line is the baseline of the paired differences. Two trainings run at a
# time, one thread each. Long: about 2-6 minutes of one core per line.
set -euo pipefail
export LC_ALL=C  # name order as the trainer sorts (bytes)
cd "$(dirname "$0")/../.."
configs="${1:-bench/landmarks/landmarks_sweep.txt}"
build="${2:-build}"
out="${3:-$build/landmark_sweep}"
train_dir=../shared/data/faces300w/train
exe="$build/tools/facetrack"
mkdir -p "$out"

# The held-out faces, linked into one directory: the trainer holds out index % 10 == 0
# of the annotated faces sorted by name (the held-out NME it prints is checked below).
held="$out/heldout"
bash bench/landmarks/link_heldout.sh "$train_dir" "$held"
# The same faces reduced to webcam size (40-90 px between the outer eye corners;
# the training faces' median is 123 px): bench/landmarks/landmarks_small_faces.py.
small="$out/heldout_small"
rm -rf "$small"
python3 bench/landmarks/landmarks_small_faces.py "$held" "$small" > /dev/null

train_one() {
  local name="$1"; shift
  # The detector's boxes are the same for every line: found once, then read from the cache.
  /usr/bin/time -v "$exe" train --data "$train_dir" --out "$out/$name.ftlm" --threads 1 \
    --detections "$out/detections.txt" "$@" > "$out/$name.log" 2>&1
  for m in 0 1; do
    rm -rf "$out/pred_${name}_m$m" "$out/small_${name}_m$m"
    "$exe" landmarks --min-confidence 0 --lead-stages 0 --mirror $m --model "$out/$name.ftlm" --out "$out/pred_${name}_m$m" "$held" 2> /dev/null
    "$exe" landmarks --min-confidence 0 --lead-stages 0 --mirror $m --model "$out/$name.ftlm" --out "$out/small_${name}_m$m" "$small" 2> /dev/null
  done
}
export -f train_one
export exe out train_dir held small
grep -v '^\s*\(#\|$\)' "$configs" | xargs -P2 -L1 bash -c 'train_one "$@"' _

names=$(grep -v '^\s*\(#\|$\)' "$configs" | awk '{print $1}')
echo "# bench/landmarks/landmarks_sweep.sh $configs: held-out NME as the trainer prints it, train time, model settings"
for n in $names; do
  printf '%-10s %s  train %s  %s\n' "$n" \
    "$(tr '\r' '\n' < "$out/$n.log" | sed -n 's/^held-out: .*mean NME /held-out NME (trainer) /p')" \
    "$(sed -n 's/.*Elapsed (wall clock) time (h:mm:ss or m:ss): //p' "$out/$n.log")" \
    "$(grep "^$n " "$configs" | cut -d' ' -f2-)"
done
echo "# one cascade (--mirror 0), paired on the held-out faces"
python3 bench/landmarks/landmarks_paired.py "$held" $(for n in $names; do echo "$out/pred_${n}_m0"; done)
echo "# with the mirrored view (--mirror 1, detection mode), paired against the first line's one cascade"
first=$(echo "$names" | head -1)
python3 bench/landmarks/landmarks_paired.py "$held" "$out/pred_${first}_m0" $(for n in $names; do echo "$out/pred_${n}_m1"; done)
echo "# the held-out faces at webcam size, one cascade (--mirror 0), paired"
python3 bench/landmarks/landmarks_paired.py "$small" $(for n in $names; do echo "$out/small_${n}_m0"; done)
echo "# the held-out faces at webcam size, with the mirrored view (--mirror 1), paired against the first line's one cascade"
python3 bench/landmarks/landmarks_paired.py "$small" "$out/small_${first}_m0" $(for n in $names; do echo "$out/small_${n}_m1"; done)
echo "# one cascade's time on the held-out faces, the models one after the other in this run"
for n in $names; do
  printf '%-10s %s\n' "$n" "$("$exe" bench-landmarks --data "$held" --model "$out/$n.ftlm" --mirror 0 --repeat 3 | grep '^regression ms/face')"
done
