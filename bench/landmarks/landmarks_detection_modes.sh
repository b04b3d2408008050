#!/usr/bin/env bash
# Ways of fitting a detector box (detection mode), compared on faces no model
# trained on: the fold models of a cross-validation run (bench/landmarks/landmarks_cv.sh)
# fit their held-out faces, and webcam-like copies of them (bench/landmarks/degrade_faces.py),
# with `facetrack landmarks` in each mode; the folds' predictions are pooled, and
# each mode is compared, paired, with the first: on all pooled faces, on the
# typical ones (--below 0.05 of landmarks_paired.py), on their LFPW part, on the
# webcam-like copies; then the real shut and open eyes of
# bench/eyes/eye_closure_faces.py. Never looks at the test set.
#   bench/landmarks/landmarks_detection_modes.sh CV_DIR NAME [BUILD_DIR] [STAGES] [FOLDS]
# CV_DIR holds NAME_fJ.ftlm and heldout_fJ/ as landmarks_cv.sh leaves them.
# Modes: cascade (--lead-stages 0), mirror (--lead-stages 0 --mirror 1, the
# cascade plus the mirrored view), leadK (--lead-stages K: K stages from the box,
# then the whole cascade from the mean shape aligned to them; the model's
# detection lead instead, if it has one), K = 1..STAGES, and stageK (leadK
# with the cascade's stages even where the model has a detection lead);
# MODES="..." picks others, also mirrorK (the cascade plus the mirrored
# view's last K stages, started from the mirrored first fit; mirrorSTAGES = mirror).
# A mode written EXE:MODE runs the program EXE instead of BUILD_DIR's (an
# earlier build kept aside, for a paired comparison of two versions).
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/../.."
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
    stage*) echo "--lead-stages ${1#stage} --model-lead 0" ;;
    *) echo "bench/landmarks/landmarks_detection_modes.sh: unknown mode $1" >&2; exit 2 ;;
  esac
}
bash bench/landmarks/cv_webcam_copies.sh "$cv_dir" "$fold_list"
photo_pools=(); webcam_pools=()
for entry in $modes; do
  exe="$build_dir/tools/facetrack"; mode="$entry"; label="$entry"
  if [[ "$entry" == *:* ]]; then
    exe="${entry%:*}"; mode="${entry##*:}"; label="$(basename "$(dirname "$(dirname "$exe")")")_$mode"
  fi
  for kind in photo webcam; do
    pool="$cv_dir/pool_modes_${model_name}_${label}_$kind"
    # shellcheck disable=SC2046
    bash bench/landmarks/cv_fit_pool.sh "$cv_dir" "$kind" "$fold_list" "$exe" "$cv_dir/$model_name" \
      "$cv_dir/pred_modes_${model_name}_${label}_$kind" "$pool" --tilted 0 $(options_of "$mode")
    if [ "$kind" = photo ]; then photo_pools+=("$pool"); else webcam_pools+=("$pool"); fi
  done
done
bash bench/landmarks/cv_pool_report.sh "$cv_dir" "$build_dir" "the first mode" "${photo_pools[@]}"
echo "# webcam-like copies of the pooled held-out faces (bench/landmarks/degrade_faces.py)"
python3 bench/landmarks/landmarks_paired.py "$cv_dir/gt_pool_webcam" "${webcam_pools[@]}"
