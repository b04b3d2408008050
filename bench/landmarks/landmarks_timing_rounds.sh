#!/usr/bin/env bash
# Detection-mode time (the fit of a detector box, plus the mirrored view if on) of a candidate landmark
# model against the shipped one, in interleaved rounds on the test faces: the
# protocol a model change must pass (docs/landmarks.md). Each round runs
# `facetrack bench-landmarks --repeat 3` on the shipped model, then on the
# candidate, and prints their timing lines only (no accuracy figure). A round
# is void if the shipped model's own detection mode exceeds LIMIT (the machine
# was loaded); the candidate passes if at least three rounds are valid and it
# stays within LIMIT in every valid one.
#   bench/landmarks/landmarks_timing_rounds.sh BUILD_DIR SHIPPED.ftlm CANDIDATE.ftlm [ROUNDS] [LIMIT_MS]
set -euo pipefail
cd "$(dirname "$0")/../.."
build="$1"; shipped="$2"; candidate="$3"; rounds="${4:-5}"; limit="${5:-0.500}"
bin="$build/tools/facetrack"
[ -x "$bin" ] || { echo "bench/landmarks/landmarks_timing_rounds.sh: $bin not built"; exit 1; }
detection_ms() {  # prints "fit mirror sum" (CPU ms) for one model: detection mode's fit of the box, the mirrored view
  "$bin" bench-landmarks --data ../shared/data/faces300w/test --model "$1" --repeat 3 |
    awk '/^detection-mode ms\/face/ {d = $3} /^mirrored view ms\/face/ {m = $4}
         END {printf "%.3f %.3f %.3f", d, m, d + m}'
}
valid=0; passed=0
echo "# round: detection mode ms (the box's fit + mirrored view if on), shipped $shipped, candidate $candidate; limit $limit ms"
for r in $(seq 1 "$rounds"); do
  read -r sc sm s <<< "$(detection_ms "$shipped")"
  read -r cc cm c <<< "$(detection_ms "$candidate")"
  verdict=$(awk -v s="$s" -v c="$c" -v l="$limit" 'BEGIN {print (s > l) ? "void" : (c <= l ? "pass" : "fail")}')
  echo "round $r: shipped $sc + $sm = $s   candidate $cc + $cm = $c   $verdict"
  [ "$verdict" = void ] && continue
  valid=$((valid + 1))
  [ "$verdict" = pass ] && passed=$((passed + 1))
done
if [ "$valid" -ge 3 ] && [ "$passed" -eq "$valid" ]; then
  echo "candidate passes: within $limit ms in all $valid valid rounds"
else
  echo "candidate does not pass: $passed of $valid valid rounds within $limit ms (3 valid rounds needed)"
fi
