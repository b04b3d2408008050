#!/bin/sh
# 5-fold cross-validation of the kernel's landmark geometry on real faces
# (protocol and shipping rule: bench/kernel/pose_cv.txt).
# usage: bench/kernel/pose_cv.sh BUILD_DIR MODE "CANDIDATE:FOCAL ..." [EXTRA eval-pose options]
#   MODE detector|gt; CANDIDATE candide|positions|refined|level|predicted; FOCAL 450|1800|...
#   predicted: refined on the landmark model's own points (`facetrack landmarks` on the dev
#   images, made once in BUILD_DIR/pose_cv/predicted_pts; each fold learns from its four
#   training folds' predictions only)
#   (run from the project root; per-fold CSVs in BUILD_DIR/pose_cv)
# STAGE=1 (detector mode; pose_cv.txt, twenty-sixth round): each fold also gets the landmark stage's
#   near-frontal table (eval-pose --stage-geometry) learned on its training folds' recorded landmark-stage
#   points (bench/kernel/pose_replay.sh's recording, made once in BUILD_DIR/pose_cv/rec), as the
#   tracker ships one; without it a fold's --geometry runs alone
set -e
BUILD=$1; MODE=$2; LIST=$3; shift 3
FT="$BUILD/tools/facetrack"
DEV=../shared/data/aflw2000/dev
OUT="$BUILD/pose_cv"
mkdir -p "$OUT"
[ "$MODE" = gt ] && GT=--gt-landmarks || GT=
TAG=$(echo "$*" | tr -c 'a-z0-9\n' '_')
if [ "${STAGE:-0}" = 1 ]; then
  [ "$MODE" = detector ] || { echo "STAGE=1 is for detector mode"; exit 2; }
  [ -d "$OUT/rec" ] || sh bench/kernel/pose_replay.sh "$BUILD" record 0 1 2 3 4
  [ -d "$OUT/stage_pts" ] || python3 bench/kernel/recorded_points.py "$OUT/rec" "$OUT/stage_pts" $DEV
  TAG="${TAG}_stage"
fi
for cf in $LIST; do
  c=${cf%:*}; f=${cf#*:}
  for j in 0 1 2 3 4; do
    if [ "$c" = candide ]; then g=candide; else
      g="$OUT/$c.$j.txt"
      if [ "$c" = predicted ]; then
        [ -d "$OUT/predicted_pts" ] || "$FT" landmarks --out "$OUT/predicted_pts" $DEV/*.jpg 2> /dev/null
        learn="--variant refined --pts-dir $OUT/predicted_pts"
      else learn="--variant $c"; fi
      [ -f "$g" ] || "$FT" learn-geometry --images $DEV $learn --folds 5 --fold $j --out "$g" > /dev/null
    fi
    stage=""
    if [ "${STAGE:-0}" = 1 ]; then
      stage="$OUT/stage.$j.txt"
      [ -f "$stage" ] || "$FT" learn-geometry --images $DEV --variant refined --pts-dir "$OUT/stage_pts" --folds 5 --fold $j \
        --out "$stage" > /dev/null
      stage="--stage-geometry $stage"
    fi
    # shellcheck disable=SC2086
    "$FT" eval-pose --images $DEV --folds 5 --fold $j --geometry "$g" $stage --focal $f $GT "$@" \
      --out "$OUT/$c.$f.$MODE$TAG.$j.csv" > /dev/null
  done
  echo; echo "candidate $c$( [ "${STAGE:-0}" = 1 ] && echo " with the stage table"), focal $f, $MODE${*:+ $*}, pooled held-out folds:"
  python3 bench/kernel/pose_pool.py "$OUT/$c.$f.$MODE$TAG."?.csv
done
