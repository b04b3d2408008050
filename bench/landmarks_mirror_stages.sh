#!/usr/bin/env bash
# How many of the cascade's last stages the mirrored view of detection mode needs:
# the fold models of a cross-validation run (bench/landmarks_cv.sh) are run on
# their held-out faces with `facetrack landmarks --mirror-stages K` for every K,
# the predictions of all folds are pooled, and each K is compared, paired, with
# one cascade (--mirror 0, the first line). Never looks at the test set.
#   bench/landmarks_mirror_stages.sh CV_DIR NAME [BUILD_DIR] [STAGES] [FOLDS]
# CV_DIR holds NAME_fJ.ftlm and heldout_fJ/ as landmarks_cv.sh leaves them; STAGES
# (default 4) is the models' number of stages.
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/.."
cv="$1"
name="$2"
build="${3:-build}"
stages="${4:-4}"
folds="${5:-0 1 2 3 4}"
exe="$build/tools/facetrack"
variants="m0"
for k in $(seq 1 "$stages"); do variants="$variants k$k"; done
for v in $variants; do
  pool="$cv/pool_mirror_${name}_$v"
  rm -rf "$pool" && mkdir -p "$pool"
  for j in $folds; do
    pred="$cv/pred_mirror_${name}_f${j}_$v"
    rm -rf "$pred"
    if [ "$v" = m0 ]; then opts="--mirror 0"; else opts="--mirror 1 --mirror-stages ${v#k}"; fi
    # shellcheck disable=SC2086
    "$exe" landmarks --min-confidence 0 $opts --model "$cv/${name}_f$j.ftlm" --out "$pred" "$cv/heldout_f$j" 2> /dev/null
    for p in "$(cd "$pred" && pwd)"/*.pts; do
      if [ -e "$p" ]; then ln -s "$p" "$pool/"; fi
    done
  done
done
for subset in gt_pool gt_pool_lfpw; do
  label="all pooled held-out faces"
  [ "$subset" = gt_pool_lfpw ] && label="their LFPW faces only"
  echo "# $label: one cascade (m0), then the mirrored view running the last K stages (kK), paired against m0"
  python3 bench/landmarks_paired.py "$cv/$subset" $(for v in $variants; do echo "$cv/pool_mirror_${name}_$v"; done)
done
