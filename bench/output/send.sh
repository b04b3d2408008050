#!/usr/bin/env bash
# The senders' cost to the processing loop and the 100k-frame receiver-away-and-back
# soak (protocol and rule: send.txt beside this script). Not a test: run by hand.
# usage: bench/output/send.sh [BUILD_DIR]
set -euo pipefail
build="${1:-build}"
exec nice "$build/tools/facetrack" bench-send --frames 3000 --rounds 6 --soak-frames 100000 --away-every 5000
