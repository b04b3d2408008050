#!/usr/bin/env bash
# Detection mode's tilted search on faces the models never trained on: the
# held-out faces of each fold of a cross-validation (bench/landmarks/landmarks_cv.sh) run
# through `facetrack landmarks` with --tilted 0 and 1 (default confidence test,
# as the tracker runs), compared by bench/landmarks/landmarks_tilted.py; then the same
# two settings on face-free strips of the training photos
# (bench/detect/background_crops.py), to count faces the tilted search adds where
# nobody is annotated. Never looks at the test set.
#   bench/landmarks/landmarks_tilted.sh CV_DIR NAME [BUILD_DIR] [FOLDS]
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/../.."
cv="$1"
name="$2"
build="${3:-build}"
folds="${4:-0 1 2 3 4}"
exe="$build/tools/facetrack"
out="$cv/tilted_$name"
rm -rf "$out" && mkdir -p "$out"
pairs=()
for j in $folds; do
  for t in 0 1; do
    "$exe" landmarks --tilted $t --model "$cv/${name}_f$j.ftlm" --out "$out/pred_f${j}_t$t" "$cv/heldout_f$j" 2> /dev/null
  done
  pairs+=("$out/pred_f${j}_t0" "$out/pred_f${j}_t1")
done
echo "# bench/landmarks/landmarks_tilted.sh $cv $name, folds $folds: held-out faces, --tilted 0 against 1"
python3 bench/landmarks/landmarks_tilted.py ../shared/data/faces300w/train "${pairs[@]}"
python3 bench/detect/background_crops.py ../shared/data/faces300w/train "$out/background" > /dev/null
for t in 0 1; do
  "$exe" landmarks --tilted $t --model models/landmarks68.ftlm --out "$out/background_t$t" "$out/background" 2> "$out/background_t$t.log" || true
  echo "background strips, --tilted $t: $(tail -1 "$out/background_t$t.log" | cut -d: -f1)"
done
