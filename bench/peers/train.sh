#!/usr/bin/env bash
# Trains the OpenCV Facemark peers on ../shared/data/faces300w/train (all 2012 faces)
# unless their model files already exist. Models and logs stay in PEERS_BUILD/models,
# outside git. Long: each takes tens of minutes of one core (see the logs for the times).
#   bench/peers/train.sh [PEERS_BUILD]
set -euo pipefail
cd "$(dirname "$0")/../.."
peers_build="${1:-build-peers}"
data="${PEERS_TRAIN_DATA:-../shared/data/faces300w/train}"
tool="$peers_build/facemark_peer"
models="$peers_build/models"
mkdir -p "$models"

# FacemarkLBF: OpenCV's defaults (5 stages, 6 trees of depth 5 per point, bagging 0.4)
# except 2 initial shapes per face instead of 10: its training is single-threaded and
# scales with faces x initial shapes, and 10 would take hours on a shared 2-core machine.
if [ ! -s "$models/lbf.model" ]; then
  echo "train: FacemarkLBF on $data (log: $models/train_lbf.log)"
  nice -n 19 stdbuf -oL "$tool" train --kind lbf --data "$data" --out "$models/lbf.model" --init-shapes 2 \
    > "$models/train_lbf.log" 2>&1
fi
# FacemarkKazemi: settings in bench/peers/kazemi_config.xml, faces scaled to 300x300.
if [ ! -s "$models/kazemi.dat" ]; then
  echo "train: FacemarkKazemi on $data (log: $models/train_kazemi.log)"
  nice -n 19 "$tool" train --kind kazemi --data "$data" --out "$models/kazemi.dat" \
    --config bench/peers/kazemi_config.xml --scale 300 > "$models/train_kazemi.log" 2>&1
fi
