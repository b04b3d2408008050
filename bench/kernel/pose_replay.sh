#!/bin/sh
# Third round of bench/kernel/pose_cv.txt: the own detector's landmarks recorded once,
# then kernel settings and the level reference compared on the recording.
# usage (from the project root):
#   bench/kernel/pose_replay.sh BUILD_DIR record J...      detector runs of folds J (shipped
#        geometry, 30 frames) that also write BUILD_DIR/pose_cv/rec/NAME.lmk (RECORD_OPTIONS:
#        more eval-pose options for the landmark stage, e.g. --track-start-modes K)
#   bench/kernel/pose_replay.sh BUILD_DIR replay NAME [eval-pose options]
#        every fold replayed with the shipped geometry, pooled (NAME labels the CSVs)
#   bench/kernel/pose_replay.sh BUILD_DIR gt NAME [eval-pose options]
#        the same with the labelled landmarks (NAME.pts)
#   bench/kernel/pose_replay.sh BUILD_DIR level NAME "LEARN_OPTIONS" [eval-pose options]
#        candidate K1: per fold J, the geometry learned without fold J (pose_cv.sh's
#        refined:J), b_J = mean pitch error of the found |yaw| <= 30 faces of the OTHER
#        folds (replayed with LEARN_OPTIONS, b = 0), then fold J scored with b = 0 (K0)
#        and b_J (K1) with the options given; pooled. FADE=cos2: candidate K3, the offset
#        b cos^2(yaw), b fitted over all found training faces; GAIN=1 (with FADE=cos2): candidate G
#        (seventh round), b and the level gain k learned together, fold J scored with both.
#        LEARN_PTS=1 (twenty-fourth round, candidate PG): the fold geometry refined on the
#        recording's own points (each face's last recorded frame, written as NAME.pts)
#        instead of the hand-annotated ones; LEARN_PTS_MAX_YAW=D (twenty-fifth round): only of
#        the faces labelled |yaw| <= D, the others adding no 2D points, or with
#        LEARN_PTS_OTHERS=hand their hand-annotated NAME.pts; STAGE_GEOMETRY=1 (with LEARN_PTS,
#        twenty-sixth round, PGF): that table as the landmark stage's near-frontal one
#        (eval-pose --stage-geometry), the hand-annotated points' table as the base
set -e
BUILD=$1; STEP=$2; shift 2
FT="$BUILD/tools/facetrack"
DEV=../shared/data/aflw2000/dev
OUT="$BUILD/pose_cv"
REC="$OUT/rec"
mkdir -p "$OUT"
pool() { python3 bench/kernel/pose_pool.py "$@"; }
# FADE=none (K1): the mean pitch error of the found |yaw| <= 30 faces of an eval-pose CSV;
# FADE=cos2 (K3): the least-squares b of pitch_err = b cos^2(yaw_est) over all found faces
FADE=${FADE:-none}
# GAIN=1 (pose_cv.txt, seventh round, candidate G): b and the gain k together, the least squares
# of pitch_err = b cos^2(yaw_est) + k cos^2(yaw_est) pitch_est over all found faces ("b k")
GAIN=${GAIN:-0}
level_and_gain_of() { python3 bench/kernel/pose_level.py "$1" cos2 --gain; }
level_of() { python3 bench/kernel/pose_level.py "$1" "$FADE"; }
recorded_points_as_pts() { python3 bench/kernel/recorded_points.py "$1" "$2" $DEV "$3" "$4"; }
case "$STEP" in
  record)
    for j in "$@"; do
      # shellcheck disable=SC2086
      "$FT" eval-pose --images $DEV --folds 5 --fold "$j" --record-landmarks "$REC" ${RECORD_OPTIONS:-} \
        --out "$OUT/record.$j.csv" > /dev/null
    done
    ;;
  replay|gt)
    NAME=$1; shift
    [ "$STEP" = gt ] && src=--gt-landmarks || src="--replay-landmarks $REC"
    for j in 0 1 2 3 4; do
      "$FT" eval-pose --images $DEV --folds 5 --fold $j $src "$@" --out "$OUT/$STEP.$NAME.$j.csv" > /dev/null
    done
    echo "$STEP $NAME ($*), pooled over the five folds:"
    pool "$OUT/$STEP.$NAME."?.csv
    ;;
  level)
    NAME=$1; LEARN=$2; shift 2
    if [ "${LEARN_PTS:-0}" = 1 ]; then
      pts="$OUT/rec_pts${LEARN_PTS_MAX_YAW:+_$LEARN_PTS_MAX_YAW}${LEARN_PTS_OTHERS:+_$LEARN_PTS_OTHERS}"
      recorded_points_as_pts "$REC" "$pts" "${LEARN_PTS_MAX_YAW:-999}" "${LEARN_PTS_OTHERS:-none}"
      learn_from="--pts-dir $pts"; gname=$(basename "$pts")
    else
      learn_from=""; gname=refined
    fi
    for j in 0 1 2 3 4; do
      g="$OUT/$gname.$j.txt"
      # shellcheck disable=SC2086
      [ -f "$g" ] || "$FT" learn-geometry --images $DEV --variant refined --folds 5 --fold $j $learn_from --out "$g" > /dev/null
      if [ "${STAGE_GEOMETRY:-0}" = 1 ]; then
        base="$OUT/refined.$j.txt"
        [ -f "$base" ] || "$FT" learn-geometry --images $DEV --variant refined --folds 5 --fold $j --out "$base" > /dev/null
        tables="--geometry $base --stage-geometry $g"
      else
        tables="--geometry $g"
      fi
      # shellcheck disable=SC2086
      "$FT" eval-pose --images $DEV --folds 5 --fold $j --other-folds $tables --replay-landmarks "$REC" \
        --level-pitch 0 $LEARN --out "$OUT/level.$NAME.train.$j.csv" > /dev/null
      if [ "$GAIN" = 1 ]; then
        set -- $(level_and_gain_of "$OUT/level.$NAME.train.$j.csv") "$@"; b=$1; k=$2; shift 2
        echo "fold $j: b = $b, k = $k (training folds, $LEARN)"
        gain="--level-gain $k"
      else
        b=$(level_of "$OUT/level.$NAME.train.$j.csv"); gain=""
        echo "fold $j: b = $b (training folds, $LEARN)"
      fi
      # shellcheck disable=SC2086
      "$FT" eval-pose --images $DEV --folds 5 --fold $j $tables --replay-landmarks "$REC" \
        --level-pitch 0 --level-fade "$FADE" "$@" --out "$OUT/level.$NAME.b0.$j.csv" > /dev/null
      # shellcheck disable=SC2086
      "$FT" eval-pose --images $DEV --folds 5 --fold $j $tables --replay-landmarks "$REC" \
        --level-pitch "$b" --level-fade "$FADE" $gain "$@" --out "$OUT/level.$NAME.bJ.$j.csv" > /dev/null
    done
    echo "K0 ($NAME: fold geometry, b = 0, $*), pooled held-out folds:"
    pool "$OUT/level.$NAME.b0."?.csv
    echo "K1 ($NAME: fold geometry, b = b_J$( [ "$GAIN" = 1 ] && echo ", k = k_J"), $*), pooled held-out folds:"
    pool "$OUT/level.$NAME.bJ."?.csv
    ;;
  *) echo "unknown step $STEP"; exit 2 ;;
esac
