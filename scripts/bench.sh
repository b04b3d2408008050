#!/usr/bin/env bash
# Runs the headline benchmark of each stage (bench/<stage>/); each prints its figures
# and the command behind them. The cross-validation and sweep scripts beside them take
# arguments and are run by hand (their records sit next to them).
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
for b in bench/landmarks/landmarks.sh bench/kernel/kernel.sh bench/eyes/blinks_cv.sh bench/tracking/track.sh bench/output/send.sh bench/peers/peers.sh; do
  echo "=== $b"
  bash "$b" "$build"
done
echo "=== bench/detect/detect_speed.py"
python3 bench/detect/detect_speed.py "$build"
echo "bench: done"
