#!/usr/bin/env bash
# Runs the benchmarks that exist; each prints its figures and the command behind them.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
for b in bench/*.sh; do [ -e "$b" ] && bash "$b" "$build"; done
echo "bench: done"
