#!/bin/sh
# Head pose on real faces with no face seen by the profile model that fits it: two folds of the AFLW2000
# dev half (face i in fold i % 2, as bench/landmarks/turned_heads_cv.sh counts them), each fold's faces
# fitted with that script's fold model (trained without them) as the profile model and the kernel's
# landmark geometry learned on the other fold. pose_cv.sh uses the bundled profile model, which is
# trained on all dev faces (turned_heads.txt, forty-first round).
# usage: bench/kernel/pose_profile_folds.sh BUILD_DIR WORK_DIR... (run from the project root)
#   each WORK_DIR is a turned_heads_cv.sh work folder (fold0.ftlm, fold1.ftlm); per-fold CSVs and model
#   folders go to BUILD_DIR/pose_profile_folds. Focal 1800 in the labels' frame, as the pose_cv headline.
# LEVEL=1 (the default since pose_cv.txt's twenty-sixth round): each fold's landmark stage recorded, and
#   the level reference learned (K3's way, bench/kernel/pose_level.py) on the other fold's replay; with
#   STAGE=1 the landmark stage's near-frontal table too (eval-pose --stage-geometry), learned on the
#   other fold's recorded points (bench/kernel/recorded_points.py), as the tracker ships them together.
#   LEVEL=0: the twenty-third round's runs, the compiled level constant with the fold's table alone
#   (since the twenty-sixth round that constant belongs with the stage table, so this mixes the two).
# FRONTAL=PREFIX (turned_heads.txt, fifty-first round): fold J's faces also fitted by the frontal model
#   PREFIXJ.ftlm (trained without them) instead of the bundled one.
# RECORD_OPTIONS="..." (LEVEL=1; turned_heads.txt, fifty-sixth round's diagnostic): more eval-pose options for
#   the landmark stage's recording, e.g. "--track-start-modes 2"; give each setting a WORK_DIR name of its own
#   (the stage tables are kept by that name).
set -e
BUILD=$1; shift
FT="$BUILD/tools/facetrack"; DEV=../shared/data/aflw2000/dev; OUT="$BUILD/pose_profile_folds"; ROOT=$(pwd)
mkdir -p "$OUT"
for j in 0 1; do
  [ -f "$OUT/geometry.$j.txt" ] || "$FT" learn-geometry --images $DEV --variant refined --folds 2 --fold $j \
    --out "$OUT/geometry.$j.txt" > /dev/null
done
for work in "$@"; do
  name=$(basename "$work")
  for j in 0 1; do
    models="$OUT/models_${name}_$j"; mkdir -p "$models"
    for f in landmarks68.ftlm candide3.wfm face_detector_mnv3.onnx; do ln -sf "$ROOT/models/$f" "$models/$f"; done
    if [ -n "${FRONTAL:-}" ]; then ln -sf "$(cd "$(dirname "$FRONTAL")" && pwd)/$(basename "$FRONTAL")$j.ftlm" "$models/landmarks68.ftlm"; fi
    ln -sf "$(cd "$work" && pwd)/fold$j.ftlm" "$models/landmarks68_profile.ftlm"
    if [ "${LEVEL:-1}" = 1 ]; then
      # shellcheck disable=SC2086
      FACETRACK_MODEL_DIR="$models" "$FT" eval-pose --images $DEV --folds 2 --fold $j --record-landmarks "$OUT/rec_$name" \
        ${RECORD_OPTIONS:-} --out "$OUT/$name.record.$j.csv" > /dev/null
    else
      FACETRACK_MODEL_DIR="$models" "$FT" eval-pose --images $DEV --folds 2 --fold $j --geometry "$OUT/geometry.$j.txt" \
        --focal 1800 --pose-frame ray --out "$OUT/$name.$j.csv" > /dev/null
    fi
  done
  if [ "${LEVEL:-1}" = 1 ]; then
    tag=$name
    if [ "${STAGE:-0}" = 1 ]; then
      tag=${name}_stage
      python3 bench/kernel/recorded_points.py "$OUT/rec_$name" "$OUT/pts_$name" $DEV
    fi
    for j in 0 1; do
      tables="--geometry $OUT/geometry.$j.txt"
      if [ "${STAGE:-0}" = 1 ]; then
        [ -f "$OUT/stage_$name.$j.txt" ] || "$FT" learn-geometry --images $DEV --variant refined --folds 2 --fold $j \
          --pts-dir "$OUT/pts_$name" --out "$OUT/stage_$name.$j.txt" > /dev/null
        tables="$tables --stage-geometry $OUT/stage_$name.$j.txt"
      fi
      # shellcheck disable=SC2086
      "$FT" eval-pose --images $DEV --folds 2 --fold $j --other-folds $tables --replay-landmarks "$OUT/rec_$name" \
        --level-pitch 0 --focal 1800 --pose-frame ray --out "$OUT/$tag.train.$j.csv" > /dev/null
      b=$(python3 bench/kernel/pose_level.py "$OUT/$tag.train.$j.csv" cos2)
      echo "fold $j: b = $b (the other fold's replay)"
      # shellcheck disable=SC2086
      "$FT" eval-pose --images $DEV --folds 2 --fold $j $tables --replay-landmarks "$OUT/rec_$name" \
        --level-pitch "$b" --level-fade cos2 --focal 1800 --pose-frame ray --out "$OUT/$tag.$j.csv" > /dev/null
    done
    name=$tag
  fi
  echo; echo "profile models of $work, focal 1800, detector --pose-frame ray, pooled held-out folds:"
  python3 bench/kernel/pose_pool.py "$OUT/$name".?.csv
done
