#!/usr/bin/env bash
# The eye closure on the ZJU blink clips (protocol: bench/eyes/blinks_cv.txt):
# per-frame AUC and lag, events at the shipped threshold, leave-two-subjects-out
# folds for the threshold and the std scale, closure durations (the mouse's
# defaults), and the eye aspect ratio of the same landmarks as a reference.
# usage: bash bench/eyes/blinks_cv.sh [BUILD_DIR] [ZJU_DIR]
set -euo pipefail
build=${1:-build}
zju=${2:-$(dirname "$0")/../../../shared/data/zju}
"$build/tools/facetrack" eval-blinks "$zju" --folds 5 --time-meter
echo
echo "# reference: 1 - eye aspect ratio of the published landmarks (no neutral)"
"$build/tools/facetrack" eval-blinks "$zju" --score ratio --folds 5 | grep -E "^all|held-out all|fold"
