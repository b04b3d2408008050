#!/usr/bin/env bash
# One line per prediction pool: how many real shut eyes, then open eyes, of
# bench/eyes/eye_closure_faces.py reach the head mouse's eye_closed_on (0.75).
#   bench/eyes/eye_counts.sh BUILD_DIR POOL...
set -euo pipefail
cd "$(dirname "$0")/../.."
build_dir="$1"; shift
for pool in "$@"; do
  python3 bench/eyes/eye_closure_faces.py --build "$build_dir" --pred "$pool" |
    awk -v p="$pool" 'function at_075(line) {  # "of N eyes >= 0.75: M" -> "M of N"
        match(line, /of [0-9]+ eyes >= 0.75: [0-9]+/); split(substr(line, RSTART, RLENGTH), w, " ")
        return w[6] " of " w[2]
      }
      /^both eyes shut/ {s = at_075($0)} /^both eyes open/ {o = at_075($0)}
      END {printf "%-60s shut %s, open %s\n", p, s, o}'
done
