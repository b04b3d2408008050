#!/usr/bin/env bash
# How many of the cascade's last stages the mirrored view needs: the fold models
# of a cross-validation run (bench/landmarks/landmarks_cv.sh) fit their held-out faces with
# the cascade from the box plus the mirrored view's last K stages (started from
# the mirrored first fit; K = STAGES is the whole cascade from the mean shape
# aligned to it), for every K, pooled and paired against the cascade alone.
# Never looks at the test set. The modes of bench/landmarks/landmarks_detection_modes.sh.
#   bench/landmarks/landmarks_mirror_stages.sh CV_DIR NAME [BUILD_DIR] [STAGES] [FOLDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
stages="${4:-4}"
modes="cascade"
for k in $(seq 1 "$stages"); do modes="$modes mirror$k"; done
MODES="$modes" exec bash bench/landmarks/landmarks_detection_modes.sh "$1" "$2" "${3:-build}" "$stages" "${5:-0 1 2 3 4}"
