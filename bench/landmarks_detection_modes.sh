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
echo "# all pooled held-out faces, paired against the cascade from the box (first line)"
python3 bench/landmarks_paired.py "$cv_dir/gt_pool" "${pools[@]}"
echo "# the typical faces: mean NME over the modes under 5%"
python3 bench/landmarks_paired.py --below 0.05 "$cv_dir/gt_pool" "${pools[@]}"
echo "# their LFPW faces only"
python3 bench/landmarks_paired.py "$cv_dir/gt_pool_lfpw" "${pools[@]}"
echo "# real eyes (bench/eye_closure_faces.py): shut eyes, then open eyes, reaching eye_closed_on 0.75"
for pool in "${pools[@]}"; do
  python3 bench/eye_closure_faces.py --build "$build_dir" --pred "$pool" |
    awk -v p="$pool" 'function at_075(line) {  # "of N eyes >= 0.75: M" -> "M of N"
        match(line, /of [0-9]+ eyes >= 0.75: [0-9]+/); split(substr(line, RSTART, RLENGTH), w, " ")
        return w[6] " of " w[2]
      }
      /^both eyes shut/ {s = at_075($0)} /^both eyes open/ {o = at_075($0)}
      END {printf "%-60s shut %s, open %s\n", p, s, o}'
done
