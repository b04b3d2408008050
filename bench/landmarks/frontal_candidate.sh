#!/bin/sh
# A frontal landmark model held against the shipped one where a frontal change costs or pays:
# the 300-W held-out tenth, still and after 10 tracked frames, and the leak-free head pose pair
# (turned_heads.txt, fifty-first to fifty-sixth rounds, whose runs this script gathers).
# usage: bench/landmarks/frontal_candidate.sh BUILD_DIR PROFILE_WORK OUT NAME=PREFIX...   (from the project root)
#   PROFILE_WORK: a turned_heads_cv.sh work folder with the profile fold models (fold0.ftlm, fold1.ftlm)
#   that the pose pair's baseline and every candidate use.
#   NAME=PREFIX: a candidate's frontal fold models PREFIX0.ftlm and PREFIX1.ftlm (fold J's models are
#   trained without AFLW fold J; a model with no AFLW face serves both: NAME=MODEL.ftlm links it as both).
# For every candidate: landmarks_paired.py --regions against the shipped model on the tenth (both fold
# models, still and held), then pose_profile_folds.sh with FRONTAL; the baseline's pose pair first.
# What a retrain alone moves (fifty-sixth round's control, the shipped command retrained): still -0.004,
# held 10 frames +0.032 +- 0.041, pose 0.05 at most on an axis; pass such a retrain as a candidate to
# pair against it too.
set -e
BUILD=$1; PROFILE_WORK=$2; OUT=$3; shift 3
FT="$BUILD/tools/facetrack"; ROOT=$(pwd); HERE="$ROOT/bench/landmarks"
mkdir -p "$OUT"; OUT=$(cd "$OUT" && pwd); PROFILE_WORK=$(cd "$PROFILE_WORK" && pwd)
bash "$HERE/link_heldout.sh" ../shared/data/faces300w/train "$OUT/tenth"

fits() {  # fits MODEL DIR: still fits in DIR/still, after 10 tracked frames in DIR/held
  "$FT" landmarks --model "$1" --out "$2/still" "$OUT/tenth" > "$2.still.log" 2>&1
  "$FT" landmarks --model "$1" --hold 10 --held-out "$2/held" --out "$2/held_first" "$OUT/tenth" > "$2.held.log" 2>&1
}

fits "$ROOT/models/landmarks68.ftlm" "$OUT/shipped"
echo "## pose, leak-free pair: baseline (the shipped frontal model)"
LEVEL=1 STAGE=1 sh bench/kernel/pose_profile_folds.sh "$BUILD" "$PROFILE_WORK" | tail -5
for spec in "$@"; do
  name=${spec%%=*}; prefix=${spec#*=}; work="$OUT/w$name"
  mkdir -p "$work"
  for j in 0 1; do
    ln -sf "$PROFILE_WORK/fold$j.ftlm" "$work/fold$j.ftlm"
    case $prefix in
      *.ftlm) model=$(cd "$(dirname "$prefix")" && pwd)/$(basename "$prefix") ;;
      *) model=$(cd "$(dirname "$prefix")" && pwd)/$(basename "$prefix")$j.ftlm ;;
    esac
    ln -sf "$model" "$work/frontal$j.ftlm"
    if [ "$j" = 1 ] && [ "$model" = "$first" ]; then  # one model for both folds: fitted once
      rm -rf "$OUT/${name}_1"; ln -s "$OUT/${name}_0" "$OUT/${name}_1"
    else
      fits "$model" "$OUT/${name}_$j"
    fi
    first=$model
  done
  echo "## $name: the 300-W tenth against the shipped model (fold 0's model, then fold 1's)"
  for kind in still held; do
    echo "# $kind"
    python3 "$HERE/landmarks_paired.py" --regions "$OUT/tenth" "$OUT/shipped/$kind" "$OUT/${name}_0/$kind" "$OUT/${name}_1/$kind" | tail -n +3
  done
  echo "## $name: pose, leak-free pair"
  FRONTAL="$work/frontal" LEVEL=1 STAGE=1 sh bench/kernel/pose_profile_folds.sh "$BUILD" "$work" | tail -5
done
