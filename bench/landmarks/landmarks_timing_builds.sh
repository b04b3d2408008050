#!/usr/bin/env bash
# Detection-mode time of two facetrack builds on the same landmark model, in
# interleaved rounds on the test faces (timing lines only, no accuracy figure):
# whether a code change moved the regression's time. Differences of 5-10% can
# come from the binaries' layout alone (docs/landmarks.md, "a caution on small
# timing differences"), so only a consistent difference over the rounds counts.
#   bench/landmarks/landmarks_timing_builds.sh OLD_BUILD NEW_BUILD [ROUNDS] [MODEL]
set -euo pipefail
cd "$(dirname "$0")/../.."
old="$1"; new="$2"; rounds="${3:-3}"; model="${4:-models/landmarks68.ftlm}"
echo "# round build: median CPU ms per face (one cascade from the box, detection mode's fit of the box, mirrored view if on, tracking mode; detection = the fit + mirrored view), $model"
for r in $(seq 1 "$rounds"); do
  for b in "$old" "$new"; do
    "$b/tools/facetrack" bench-landmarks --data ../shared/data/faces300w/test --model "$model" --repeat 3 2> /dev/null |
      awk -v r="$r" -v b="$b" '/^regression ms\/face/ {c = $3} /^detection-mode ms\/face/ {d = $3}
        /^mirrored view ms\/face/ {m = $4} /^tracking-mode ms\/face/ {t = $3}
        END {if (d == "") d = c
             printf "round %s %s: cascade %.3f detection fit %.3f mirror %.3f tracking %.3f detection %.3f\n", r, b, c, d, m, t, d + m}'
  done
done
