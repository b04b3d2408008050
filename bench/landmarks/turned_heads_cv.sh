#!/usr/bin/env bash
# Turned heads on two folds of the shared AFLW2000 dev half (protocol: turned_heads.txt).
# usage: bench/landmarks/turned_heads_cv.sh BUILD_DIR WORK_DIR [CANDIDATE...]
#   Trains the profile model of each fold into WORK_DIR (kept: an existing foldJ.ftlm is reused),
#   runs `facetrack landmarks` for every candidate on all dev faces with each fold's model,
#   prints the by-|yaw| table of the pooled held-out faces (foldJ's model on fold J only), and
#   the face-free crops each candidate accepts. Candidates: A-F (Haar profile cascade; default
#   A-E) and G, H (the CNN detector; turned_heads.txt, third round).
#   BASELINE (default A) is the candidate the others are paired against. PROFILE_DETECTOR (default
#   "--detector haarcascade_profileface.xml") is what the fold models' box mapping is fitted to;
#   candidate I: PROFILE_DETECTOR="--cnn-detector models/face_detector_mnv3.onnx" in a WORK of its own;
#   J10, J100 (fourth round): the same with "--confidence-ridge 10" / "100" added to it.
#   N25, N10, N0 (sixth round): J10's models and search with --cnn-side-margin 0.25 / 0.1 / 0.
#   Q0, Q2 (seventh round): N10 with --profile-contest 0 / 0.2.
#   V90, V60 (eighth round): Q0's search with fold models trained with "--confidence-yaw 90" / "60"
#   added to PROFILE_DETECTOR, each in a WORK of its own.
#   X3, X3F (ninth round): Q0 with --cnn-refine 3 (profile sides) / and --cnn-refine-frontal 1.
#   Y3 (tenth round): X3 with --track-refine 3 (the passes in tracking mode too: HOLD only).
#   Z3 (eleventh round): Y3 with --cnn-refine-confirm 1; Z3m (twelfth): with --cnn-refine-confirm 2.
#   F45 (thirteenth round): Q0's search with FRONTAL=PREFIX set: fold J's faces fitted by the frontal
#   model PREFIXJ.ftlm (trained without fold J) instead of the shipped one (FRONTAL applies to every
#   candidate; the fifty-first round runs D33 with it).
#   R30, R45 (fourteenth round): Q0 with --cnn-roll 30 / 45 (R30 is the default since; the CNN
#   candidates before it say --cnn-roll 0, as they were run).
#   S10, S05 (fifteenth round): R30 with the CNN's least score 0.1 / 0.05.
#   RZ1, RZ2 (sixteenth round): R30 with Z3's / Z3m's refinement passes (RZ1 is the default since;
#   the CNN candidates before it say --cnn-refine 0 --cnn-refine-confirm 0 --track-refine 0 where
#   they ran without them).
#   RB (seventeenth round): RZ1 with --cnn-roll-best 1.
#   C1 (nineteenth round): RZ1 with --cnn-colour 1; C2 (twentieth): with --cnn-colour 2 (the default
#   since; the CNN candidates before it say --cnn-colour 0, as they were run).
#   P40, P30 (twenty-second round): C2 with the CNN box's profile fits accepted at confidence 0.4 / 0.3;
#   K40: its frontal fits at 0.4 too. T15, T15S (twenty-third round): C2 with the largest refused CNN box
#   fitted again from starts moved sideways by 0.15 of its width / and scaled by 0.85, 1.15.
#   FR60 (twenty-sixth round): C2 with the CNN also on the frame turned by +-60 degrees.
#   PAR, PA80 (twenty-eighth round): C2 with fold models trained with "--augment 40 --train-restart" /
#   "--augment 80" added to PROFILE_DETECTOR, each in a WORK of its own.
#   PARL1, PAR60 (twenty-ninth round): PAR's way with "--augment 40 --train-restart --lambda 1" /
#   "--augment 60 --train-restart".
#   FB25, FB28 (thirty-first round): C2 with the hand-over back to frontal below 25 / 28 degrees.
#   AG02, AG03, AG05 (thirty-second round): C2 with tracking mode's hand-over only where the two views'
#   fits agree within 0.02 / 0.03 / 0.05 (--hand-over-agreement; only the held frames change).
#   D33: the defaults since the thirty-third round (C2 with FR60's turned frame and AG03's agreement).
#   Every candidate runs with --cnn-frame-roll 0 --hand-over-agreement 0 before its own options (as
#   the candidates before those defaults were run).
#   SG, FR60G (twenty-seventh round): C2 / FR60 with a CNN box's fit refused when its points' box is
#   under half the box's size.
#   PROFILE_MIN_YAW=DEG (thirty-eighth round): the fold models' training faces from |yaw| DEG (profile_faces.py
#   --min-yaw; default its 25); PROFILE_W300_MIN_YAW=DEG the 300-W faces' bound apart (--w300-min-yaw).
#   PROFILE_TWICE_FROM=DEG (forty-first round): the fold models' training faces at |yaw| >= DEG written twice
#   (profile_faces.py --twice-from).
#   PROFILE_TURNED=DIR (forty-eighth round): the fold models' training faces with the turned copies of
#   `facetrack turn-stills --images DEV --out DIR` whose source is a training fold's face (profile_faces.py
#   --turned).
#   PROFILE_EXTRA="OPTIONS" (forty-ninth round): more `train` options for the fold models (after PROFILE=shipped's).
#   HOLD=N (fourth round: 10) runs every candidate with --hold N and prints each fold's held line.
#   FACES=N (eighteenth round: 3) runs every candidate with --faces N; MATCH=D then prints each table
#   by the labelled-face protocol too (aflw_yaw.py --match D), and the paired lines by it.
#   PF25, PF20 (forty-fourth round): D33 with the hand-over to the profile view from 25 / 20 degrees (PF20:
#   back to frontal below 15). PF22, PF23 (forty-fifth round): from 22 / 23, back below 17 / 18.
#   PROFILE=shipped: the fold models trained as the bundled profile model is (models/README.md; the
#   forty-first round's MY10W): PROFILE_MIN_YAW=10 PROFILE_W300_MIN_YAW=25 PROFILE_TWICE_FROM=25 and
#   PROFILE_DETECTOR="--cnn-detector models/face_detector_mnv3.onnx --confidence-ridge 10 --augment 40 --train-restart".
set -euo pipefail
if [ "${PROFILE:-}" = shipped ]; then
  PROFILE_MIN_YAW=10; PROFILE_W300_MIN_YAW=25; PROFILE_TWICE_FROM=25
  PROFILE_DETECTOR="--cnn-detector models/face_detector_mnv3.onnx --confidence-ridge 10 --augment 40 --train-restart"
fi
BUILD=${1:?BUILD_DIR}; WORK=${2:?WORK_DIR}; shift 2
CANDIDATES=${*:-A B C D E}
HERE=$(cd "$(dirname "$0")" && pwd); ROOT=$(cd "$HERE/../.." && pwd)
FT="$BUILD/tools/facetrack"; DEV="$ROOT/../shared/data/aflw2000/dev"; W300="$ROOT/../shared/data/faces300w/train"
SETTINGS="--stages 4 --augment 20 --lambda 0.5 --iods 24,48,56,64 --cells 3,4,4,3 --rank 40 --pca-dims 32
  --small-starts 6 --descriptor rootsift --shape-prior 0.02 --prior-every-stage --photometric 0.75
  --one-view ${PROFILE_DETECTOR:---detector haarcascade_profileface.xml} ${PROFILE_EXTRA:-}"
mkdir -p "$WORK"
for j in 0 1; do
  if [ ! -f "$WORK/fold$j.ftlm" ]; then
    python3 "$HERE/profile_faces.py" "$WORK/fold$j" --aflw "$DEV" --w300 "$W300" --folds 2 --exclude-fold $j ${PROFILE_MIN_YAW:+--min-yaw $PROFILE_MIN_YAW} ${PROFILE_W300_MIN_YAW:+--w300-min-yaw $PROFILE_W300_MIN_YAW} ${PROFILE_TWICE_FROM:+--twice-from $PROFILE_TWICE_FROM} ${PROFILE_TURNED:+--turned $PROFILE_TURNED}
    # shellcheck disable=SC2086
    nice "$FT" train --data "$WORK/fold$j" --out "$WORK/fold$j.ftlm" $SETTINGS --threads 2 > "$WORK/fold$j.log" 2>&1
  fi
done
for j in 0 1; do  # fold J's images, linked
  [ -d "$WORK/dev_fold$j" ] && continue
  mkdir -p "$WORK/dev_fold$j"
  ls "$DEV"/*.pts | sort | awk -v j=$j 'NR % 2 == (j + 1) % 2' | while read -r p; do
    ln -s "${p%.pts}.jpg" "$WORK/dev_fold$j/"
  done
done
[ -d "$WORK/background" ] || python3 "$ROOT/bench/detect/background_crops.py" "$W300" "$WORK/background" > /dev/null
args_of() {  # every candidate as it was run: the options later rounds made defaults, off
  echo "--cnn-frame-roll 0 --hand-over-agreement 0 $(candidate_args "$1")"
}
candidate_args() {  # A-F are the first round's (Haar profile cascade only: --cnn 0), G-H the third's
  # Every CNN candidate's hand-over and search; the options of later rounds, off (as the candidates
  # before them ran); RZ1's search (the rolled starts and the refinement passes) for its successors.
  local cnn="--profile-from 30 --frontal-below 20 --cnn 1"
  local off="--cnn-roll 0 --cnn-refine 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0"
  local rz="$cnn --haar-profile 0 --profile-contest 0 --cnn-roll 30 --cnn-refine 3 --track-refine 3"
  case $1 in
    A) echo "--profile 0 --cnn 0 --profile-contest -1" ;;
    B) echo "--profile-from 40 --frontal-below 25 --cnn 0 --profile-contest -1" ;;
    C) echo "--profile-from 30 --frontal-below 20 --cnn 0 --profile-contest -1" ;;
    D) echo "--profile-from 55 --frontal-below 25 --cnn 0 --profile-contest -1" ;;
    E) echo "--profile-from 999 --frontal-below 25 --cnn 0 --profile-contest -1" ;;
    F) echo "${F_ARGS:---profile-from 40 --frontal-below 25} --profile-neighbors 2 --cnn 0 --profile-contest -1" ;;  # as run (B + min_neighbors 2)
    G) echo "$cnn --haar-profile 0 --cnn-side-margin 0.5 --profile-contest -1 $off" ;;
    H) echo "$cnn --haar-profile 1 --cnn-side-margin 0.5 --profile-contest -1 $off" ;;
    I|J*) echo "$cnn --haar-profile 0 --cnn-side-margin 0.5 --profile-contest -1 $off" ;;  # G's search, fold models fitted to the CNN (PROFILE_DETECTOR)
    N25) echo "$cnn --haar-profile 0 --cnn-side-margin 0.25 --profile-contest -1 $off" ;;  # sixth round
    N10) echo "$cnn --haar-profile 0 --cnn-side-margin 0.1 --profile-contest -1 $off" ;;
    N0) echo "$cnn --haar-profile 0 --cnn-side-margin 0 --profile-contest -1 $off" ;;
    Q0) echo "$cnn --haar-profile 0 --profile-contest 0 $off" ;;  # seventh round
    Q2) echo "$cnn --haar-profile 0 --profile-contest 0.2 $off" ;;
    X3) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-refine 3 --cnn-roll 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0" ;;  # ninth round
    X3F) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-refine 3 --cnn-refine-frontal 1 --cnn-roll 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0" ;;
    Y3) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-refine 3 --track-refine 3 --cnn-roll 0 --cnn-refine-confirm 0 --cnn-colour 0" ;;  # tenth round
    Z3) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-refine 3 --cnn-refine-confirm 1 --track-refine 3 --cnn-roll 0 --cnn-colour 0" ;;  # eleventh round
    Z3m) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-refine 3 --cnn-refine-confirm 2 --track-refine 3 --cnn-roll 0 --cnn-colour 0" ;;  # twelfth round
    R30) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-roll 30 --cnn-refine 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0" ;;  # fourteenth round
    R45) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-roll 45 --cnn-refine 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0" ;;
    S10) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-roll 30 --cnn-score 0.1 --cnn-refine 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0" ;;  # fifteenth round
    S05) echo "$cnn --haar-profile 0 --profile-contest 0 --cnn-roll 30 --cnn-score 0.05 --cnn-refine 0 --cnn-refine-confirm 0 --track-refine 0 --cnn-colour 0" ;;
    RZ1) echo "$rz --cnn-refine-confirm 1 --cnn-colour 0" ;;  # sixteenth round
    C1) echo "$rz --cnn-refine-confirm 1 --cnn-colour 1" ;;  # nineteenth round
    C2) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2" ;;  # twentieth round
    RZ2) echo "$rz --cnn-refine-confirm 2 --cnn-colour 0" ;;
    RB) echo "$rz --cnn-refine-confirm 1 --cnn-roll-best 1 --cnn-colour 0" ;;  # seventeenth round
    P40) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-profile-confidence 0.4" ;;  # twenty-second round
    P30) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-profile-confidence 0.3" ;;
    T15) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-shift-starts 0.15" ;;  # twenty-third round
    T15S) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-shift-starts 0.15 --cnn-scale-starts 0.15" ;;
    FR60) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-frame-roll 60" ;;  # twenty-sixth round
    SG) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-min-fit-share 0.5" ;;  # twenty-seventh round
    FR60G) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-frame-roll 60 --cnn-min-fit-share 0.5" ;;
    PF20|PF22|PF23|PF25) echo "$(candidate_args D33) --profile-from ${1#PF} --frontal-below $((${1#PF} - 5))" ;;  # forty-fourth / fifth rounds (the last of each option counts)
    FB25|FB28) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --frontal-below ${1#FB}" ;;  # thirty-first round (the last --frontal-below counts)
    D33) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-frame-roll 60 --hand-over-agreement 0.03" ;;  # the defaults since the thirty-third round
    AG02|AG03|AG05) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --hand-over-agreement 0.${1#AG}" ;;  # thirty-second round
    K40) echo "$rz --cnn-refine-confirm 1 --cnn-colour 2 --cnn-profile-confidence 0.4 --cnn-frontal-confidence 0.4" ;;
    F45) echo "$cnn --haar-profile 0 --profile-contest 0 $off" ;;  # thirteenth round (FRONTAL)
    V*) echo "$cnn --haar-profile 0 --profile-contest 0 $off" ;;  # eighth round: Q0's search, fold models per PROFILE_DETECTOR
  esac
}
for c in $CANDIDATES; do
  pooled="$WORK/pred_$c"; rm -rf "$pooled"; mkdir -p "$pooled"
  crops=0
  for j in 0 1; do
    out="$WORK/pred_${c}_fold$j"; rm -rf "$out"
    # shellcheck disable=SC2046
    hold=""; [ -n "${HOLD:-}" ] && hold="--hold $HOLD"
    frontal=""; [ -n "${FRONTAL:-}" ] && frontal="--model ${FRONTAL}$j.ftlm"
    faces=""; [ -n "${FACES:-}" ] && faces="--faces $FACES"
    # shellcheck disable=SC2046,SC2086
    nice "$FT" landmarks --out "$out" --profile-model "$WORK/fold$j.ftlm" $frontal $(args_of $c) $hold $faces "$WORK/dev_fold$j" 2> "$out.log" || true
    grep "^held" "$out.log" | sed "s/^/fold $j: /" || true
    find "$out" -name '*.pts' -exec mv {} "$pooled/" \;
    bg="$WORK/bg_${c}_fold$j"; rm -rf "$bg"
    # shellcheck disable=SC2046
    # shellcheck disable=SC2086
    nice "$FT" landmarks --out "$bg" --profile-model "$WORK/fold$j.ftlm" $frontal $(args_of $c) "$WORK/background" 2> /dev/null || true
    crops=$((crops + $(find "$bg" -name '*.pts' | wc -l)))
  done
  echo "## candidate $c: facetrack landmarks $(args_of $c) (pooled held-out faces of both folds)"
  python3 "$HERE/aflw_yaw.py" "$pooled" --data "$DEV" | tail -n +2
  if [ -n "${MATCH:-}" ]; then
    echo "## the same, the labelled face (--match $MATCH)"
    python3 "$HERE/aflw_yaw.py" "$pooled" --data "$DEV" --match "$MATCH" | tail -n +2
  fi
  echo "face-free crops accepted: $crops of $((2 * $(find "$WORK/background/" -name '*.png' | wc -l))) (both fold models)"
done
BASE=${BASELINE:-A}
if [ -d "$WORK/pred_$BASE" ]; then
  for c in $CANDIDATES; do
    [ "$c" = "$BASE" ] && continue
    echo "## paired against $BASE: $c"
    python3 "$HERE/aflw_yaw.py" "$WORK/pred_$BASE" "$WORK/pred_$c" --data "$DEV" | grep paired
    if [ -n "${MATCH:-}" ]; then
      python3 "$HERE/aflw_yaw.py" "$WORK/pred_$BASE" "$WORK/pred_$c" --data "$DEV" --match "$MATCH" | grep paired |
        sed 's/^/labelled face: /'
    fi
  done
fi
