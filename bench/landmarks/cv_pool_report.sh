#!/usr/bin/env bash
# The paired report of prediction pools on a cross-validation run's pooled
# held-out faces (bench/landmarks/landmarks_cv.sh leaves gt_pool and gt_pool_lfpw in
# CV_DIR): every pool against the first, on all faces, on the typical ones
# (mean NME over the pools under 5%), on their LFPW part, then the real shut and
# open eyes (bench/eyes/eye_counts.sh).
#   bench/landmarks/cv_pool_report.sh CV_DIR BUILD_DIR FIRST_LABEL POOL...
set -euo pipefail
cd "$(dirname "$0")/../.."
cv_dir="$1"; build_dir="$2"; first="$3"; shift 3
echo "# all pooled held-out faces, paired against $first (first line)"
python3 bench/landmarks/landmarks_paired.py "$cv_dir/gt_pool" "$@"
echo "# the typical faces: mean NME over the pools under 5%"
python3 bench/landmarks/landmarks_paired.py --below 0.05 "$cv_dir/gt_pool" "$@"
echo "# their LFPW faces only"
python3 bench/landmarks/landmarks_paired.py "$cv_dir/gt_pool_lfpw" "$@"
echo "# real eyes (bench/eyes/eye_closure_faces.py): shut eyes, then open eyes, reaching eye_closed_on 0.75"
bash bench/eyes/eye_counts.sh "$build_dir" "$@"
