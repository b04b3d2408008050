#!/usr/bin/env bash
# Landmark models of a cross-validation run (bench/landmarks/landmarks_cv.sh) compared in
# detection mode on the faces they never trained on, as photos and as webcam
# frames: each fold model fits its held-out faces and webcam-like copies of them
# (bench/landmarks/degrade_faces.py: reduced to 64 px between the outer eye corners, blur,
# contrast, tone curve, noise, JPEG) with `facetrack landmarks`; the folds'
# predictions are pooled and each model is compared, paired, with the first:
# on all pooled faces, on the typical ones (landmarks_paired.py --below 0.05), on
# their LFPW part and on the webcam-like copies; then the real shut and open
# eyes of bench/eyes/eye_closure_faces.py. Never looks at the test set.
#   bench/landmarks/landmarks_cv_models.sh CV_DIR BUILD_DIR NAME... (FOLDS="0 1 2 3 4", LEAD=1)
# CV_DIR holds NAME_fJ.ftlm and heldout_fJ/ as landmarks_cv.sh leaves them.
set -euo pipefail
export LC_ALL=C
cd "$(dirname "$0")/../.."
cv_dir="$1"; build_dir="$2"; shift 2
folds="${FOLDS:-0 1 2 3 4}"; lead="${LEAD:-1}"
exe="$build_dir/tools/facetrack"
bash bench/landmarks/cv_webcam_copies.sh "$cv_dir" "$folds"
photo_pools=(); webcam_pools=()
for name in "$@"; do
  for kind in photo webcam; do
    pool="$cv_dir/pool_models_${name}_$kind"
    bash bench/landmarks/cv_fit_pool.sh "$cv_dir" "$kind" "$folds" "$exe" "$cv_dir/$name" "$cv_dir/pred_models_${name}_$kind" \
      "$pool" --lead-stages "$lead"
    if [ "$kind" = photo ]; then photo_pools+=("$pool"); else webcam_pools+=("$pool"); fi
  done
done
bash bench/landmarks/cv_pool_report.sh "$cv_dir" "$build_dir" "the first model, detection mode (--lead-stages $lead)" \
  "${photo_pools[@]}"
echo "# webcam-like copies of the pooled held-out faces (bench/landmarks/degrade_faces.py)"
python3 bench/landmarks/landmarks_paired.py "$cv_dir/gt_pool_webcam" "${webcam_pools[@]}"
