#!/usr/bin/env bash
# Webcam-like copies of a cross-validation run's held-out faces
# (bench/landmarks/degrade_faces.py; made once per fold, kept in CV_DIR/webcam_fJ) and
# their annotations pooled in CV_DIR/gt_pool_webcam.
#   bench/landmarks/cv_webcam_copies.sh CV_DIR "FOLDS"
set -euo pipefail
cd "$(dirname "$0")/../.."
cv_dir="$1"; folds="$2"
rm -rf "$cv_dir/gt_pool_webcam" && mkdir -p "$cv_dir/gt_pool_webcam"
for j in $folds; do
  if [ ! -d "$cv_dir/webcam_f$j" ]; then
    python3 bench/landmarks/degrade_faces.py "$cv_dir/heldout_f$j" "$cv_dir/webcam_f$j" > /dev/null
  fi
  cp "$cv_dir/webcam_f$j"/*.pts "$cv_dir/gt_pool_webcam/"
done
