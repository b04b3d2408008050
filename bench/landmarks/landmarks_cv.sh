#!/usr/bin/env bash
# Cross-validation of landmark model settings on the training faces: each line of
# a config file is trained once per fold (fold J holds out faces J, J+10, J+20, ...
# by name: `facetrack train --holdout-offset J`), run on the faces that fold held
# out, and the predictions of all folds are pooled. The paired comparison then
# covers FOLDS x ~185 faces instead of the ~185 of one held-out set
# (bench/landmarks/landmarks_sweep.sh), and the LFPW part of them, the test set's kind, is
# compared on its own. Never looks at the test set.
#   bench/landmarks/landmarks_cv.sh CONFIGS [BUILD_DIR] [OUT_DIR] [FOLDS]
# CONFIGS: lines "NAME train-options..." as for landmarks_sweep.sh (the first line
# is the baseline); FOLDS: the offsets to run (default "0 1 2 3 4"). Two trainings
# run at a time, one thread each: about 1.5 minutes of one core per line and fold.
set -euo pipefail
export LC_ALL=C  # name order as the trainer sorts (bytes)
cd "$(dirname "$0")/../.."
configs="$1"
build="${2:-build}"
out="${3:-$build/landmark_cv}"
folds="${4:-0 1 2 3 4}"
train_dir=../shared/data/faces300w/train
exe="$build/tools/facetrack"
mkdir -p "$out"

# Each fold's held-out faces, linked into one directory per fold and into the pool.
rm -rf "$out"/heldout_f* "$out/gt_pool" "$out/gt_pool_lfpw"
mkdir -p "$out/gt_pool" "$out/gt_pool_lfpw"
for j in $folds; do
  bash bench/landmarks/link_heldout.sh "$train_dir" "$out/heldout_f$j" "$j"
  cp -P "$out/heldout_f$j"/*.pts "$out/gt_pool/"
  cp -P "$out/heldout_f$j"/lfpw_*.pts "$out/gt_pool_lfpw/"
done

train_fold() {
  local j="$1" name="$2"; shift 2
  local model="$out/${name}_f$j.ftlm"
  "$exe" train --data "$train_dir" --out "$model" --threads 1 --holdout-every 10 --holdout-offset "$j" \
    --detections "$out/detections_f$j.txt" "$@" > "$out/${name}_f$j.log" 2>&1
  # m0: the cascade from the box; m1: that and the mirrored view (detection mode
  # before the restart); d: detection mode (the restart, --lead-stages 1).
  for m in m0 m1 d; do
    case "$m" in
      m0) opts="--lead-stages 0 --mirror 0" ;;
      m1) opts="--lead-stages 0 --mirror 1" ;;
      d) opts="--lead-stages 1 --mirror 0" ;;
    esac
    rm -rf "$out/pred_${name}_f${j}_$m"
    # shellcheck disable=SC2086
    "$exe" landmarks --min-confidence 0 $opts --model "$model" --out "$out/pred_${name}_f${j}_$m" \
      "$out/heldout_f$j" 2> /dev/null
  done
}
export -f train_fold
export exe out train_dir
for j in $folds; do
  grep -v '^\s*\(#\|$\)' "$configs" | sed "s/^/$j /"
done | xargs -P2 -L1 bash -c 'train_fold "$@"' _

names=$(grep -v '^\s*\(#\|$\)' "$configs" | awk '{print $1}')
for n in $names; do
  for m in m0 m1 d; do
    rm -rf "$out/pool_${n}_$m" && mkdir -p "$out/pool_${n}_$m"
    for j in $folds; do
      pred="$(cd "$out/pred_${n}_f${j}_$m" && pwd)"
      for p in "$pred"/*.pts; do
        if [ -e "$p" ]; then ln -s "$p" "$out/pool_${n}_$m/"; fi
      done
    done
  done
done
first=$(echo "$names" | head -1)
echo "# bench/landmarks/landmarks_cv.sh $configs, folds $folds: trainer's held-out NME per fold (its own fit of the box)"
for n in $names; do
  printf '%-12s' "$n"
  for j in $folds; do
    printf ' %s' "$(tr '\r' '\n' < "$out/${n}_f$j.log" | sed -n 's/^held-out: .*mean NME //p')"
  done
  printf '   %s\n' "$(grep "^$n " "$configs" | cut -d' ' -f2-)"
done
for subset in gt_pool gt_pool_lfpw; do
  label="all pooled held-out faces"
  [ "$subset" = gt_pool_lfpw ] && label="their LFPW faces only"
  echo "# $label, one cascade (--lead-stages 0 --mirror 0), paired"
  python3 bench/landmarks/landmarks_paired.py "$out/$subset" $(for n in $names; do echo "$out/pool_${n}_m0"; done)
  echo "# $label, with the mirrored view (--lead-stages 0 --mirror 1), paired against the first line's mirrored view"
  python3 bench/landmarks/landmarks_paired.py "$out/$subset" $(for n in $names; do echo "$out/pool_${n}_m1"; done)
  echo "# $label, detection mode (--lead-stages 1: the restart), paired against the first line's"
  python3 bench/landmarks/landmarks_paired.py "$out/$subset" $(for n in $names; do echo "$out/pool_${n}_d"; done)
done
