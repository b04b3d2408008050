#!/usr/bin/env bash
# Ways of fitting a detector box (detection mode), compared on faces no model
# trained on: the fold models of a cross-validation run (bench/landmarks_cv.sh)
# fit their held-out faces with `facetrack landmarks` in each mode, the folds'
# predictions are pooled, and each mode is compared, paired, with the cascade
# from the box alone (the first line): on all pooled faces, on the typical ones
# (--below 0.05 of landmarks_paired.py) and on their LFPW part; then the real
# shut and open eyes of bench/eye_closure_faces.py. Never looks at the test set.
#   bench/landmarks_detection_modes.sh CV_DIR NAME [BUILD_DIR] [STAGES] [FOLDS]
# CV_DIR holds NAME_fJ.ftlm and heldout_fJ/ as landmarks_cv.sh leaves them.
# Modes: cascade (--lead-stages 0), mirror (--lead-stages 0 --mirror 1, the
# cascade plus the mirrored view), leadK (--lead-stages K: K stages from the box,
# then the whole cascade from the mean shape aligned to them), K = 1..STAGES;
# MODES="..." picks others, also mirrorK (the cascade plus the mirrored view's
# last K stages, started from the mirrored first fit; mirrorSTAGES = mirror).
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/.."
cv_dir="$1"; model_name="$2"; build_dir="${3:-build}"; stage_count="${4:-4}"; fold_list="${5:-0 1 2 3 4}"
modes="cascade mirror"
for k in $(seq 1 "$stage_count"); do modes="$modes lead$k"; done
modes="${MODES:-$modes}"
options_of() {
  case "$1" in
    cascade) echo "--lead-stages 0" ;;
    mirror) echo "--lead-stages 0 --mirror 1" ;;
    mirror*) echo "--lead-stages 0 --mirror 1 --mirror-stages ${1#mirror}" ;;
    lead*) echo "--lead-stages ${1#lead}" ;;
    *) echo "bench/landmarks_detection_modes.sh: unknown mode $1" >&2; exit 2 ;;
  esac
}
pools=()
for mode in $modes; do
  pool="$cv_dir/pool_modes_${model_name}_$mode"
  rm -rf "$pool" && mkdir -p "$pool"
  for j in $fold_list; do
    pred="$cv_dir/pred_modes_${model_name}_f${j}_$mode"
    rm -rf "$pred"
    # shellcheck disable=SC2046
    "$build_dir/tools/facetrack" landmarks --min-confidence 0 --tilted 0 $(options_of "$mode") \
      --model "$cv_dir/${model_name}_f$j.ftlm" --out "$pred" "$cv_dir/heldout_f$j" 2> /dev/null
    for p in "$(cd "$pred" && pwd)"/*.pts; do
      if [ -e "$p" ]; then ln -s "$p" "$pool/"; fi
    done
  done
  pools+=("$pool")
done
bash bench/cv_pool_report.sh "$cv_dir" "$build_dir" "the cascade from the box" "${pools[@]}"
