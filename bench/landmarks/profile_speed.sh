#!/usr/bin/env bash
# The profile search's cost and what it finds, for detector settings side by side
# (protocol and rule: turned_heads.txt, "Profile search speed").
# usage: bench/landmarks/profile_speed.sh BUILD_DIR WORK_DIR [--speed-only|--found-only] "NAME FLAGS"...
#   e.g. bench/landmarks/profile_speed.sh build work "O --profile-min-face 0 --profile-step 0" \
#          "P2 --profile-min-face 90 --profile-step 1.2"
#   Speed: `facetrack bench-landmarks --data $DATA --repeat 1 FLAGS`, its profile-search line, for each
#   candidate in the order given (repeat a name to interleave). Found: `facetrack landmarks` with the
#   shipped models on all dev faces and on the face-free strips of the 300-W training photos, scored
#   by aflw_yaw.py; the first candidate is the reference of the paired differences.
#   DATA (default ../shared/data/aflw2000/dev) sets the faces of the speed runs, FOUND_DATA (default
#   the same) those of the found runs: an AFLW2000 layout with labels.csv (a subset of the dev half).
set -euo pipefail
BUILD=${1:?BUILD_DIR}; WORK=${2:?WORK_DIR}; shift 2
MODE=both
case ${1:-} in --speed-only) MODE=speed; shift ;; --found-only) MODE=found; shift ;; esac
HERE=$(cd "$(dirname "$0")" && pwd); ROOT=$(cd "$HERE/../.." && pwd)
FT="$BUILD/tools/facetrack"; DATA=${DATA:-$ROOT/../shared/data/aflw2000/dev}
DEV=${FOUND_DATA:-$ROOT/../shared/data/aflw2000/dev}
mkdir -p "$WORK"
if [ "$MODE" != found ]; then
  for c in "$@"; do
    name=${c%% *}; flags=${c#* }
    # shellcheck disable=SC2086
    echo "$name: $(nice "$FT" bench-landmarks --data "$DATA" --repeat 1 $flags | grep 'profile search')"
  done
fi
[ "$MODE" = speed ] && exit 0
W300="$ROOT/../shared/data/faces300w/train"
[ -d "$WORK/background" ] || python3 "$ROOT/bench/detect/background_crops.py" "$W300" "$WORK/background" > /dev/null
dirs=()
for c in "$@"; do
  name=${c%% *}; flags=${c#* }
  out="$WORK/pred_$name"; bg="$WORK/bg_$name"
  [[ " ${dirs[*]:-} " == *" $out "* ]] && continue  # a name repeated for interleaved timing is scored once
  if [ ! -d "$bg" ]; then  # kept: WORK's predictions of an earlier run are scored again
    # shellcheck disable=SC2086
    nice "$FT" landmarks --out "$out" $flags "$DEV" 2> /dev/null || true
    # shellcheck disable=SC2086
    nice "$FT" landmarks --out "$bg" $flags "$WORK/background" 2> /dev/null || true
  fi
  echo "## $name: facetrack landmarks $flags"
  python3 "$HERE/aflw_yaw.py" "$out" --data "$DEV" | tail -n +2
  echo "face-free crops accepted: $(find "$bg" -name '*.pts' | wc -l) of $(find "$WORK/background" -name '*.png' | wc -l)"
  dirs+=("$out")
done
first=${dirs[0]}
for d in "${dirs[@]:1}"; do
  echo "## paired: $(basename "$d") - $(basename "$first")"
  python3 "$HERE/aflw_yaw.py" "$first" "$d" --data "$DEV" | grep paired
done
