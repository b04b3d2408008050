#!/usr/bin/env bash
# Real-face pose regression test (issue 22): `facetrack eval-pose` on six labelled
# AFLW2000-3D faces (tests/data/aflw2000) must find them and keep the pose error
# within bounds, with the labelled landmarks (the kernel alone) and with the own
# detector; and eval-pose's bad input. The shipped geometry was learned on the
# development half these faces come from: this guards against regressions, it is not
# a held-out figure (those are in docs/kernel.md, "Real faces").
# usage: test_eval_pose_cli.sh FACETRACK_BINARY DATA_DIR CASE
set -euo pipefail
bin="$1"; data="$2"; case_name="$3"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Fields of the "all" row: faces found MAE(yaw pitch roll mean) bias(yaw pitch roll) geodesic.
all_row() { awk '$1 == "all" { print }' "$1"; }
# Checks found == faces and the mean MAE and mean geodesic against bounds.
check() {
  local row; row="$(all_row "$1")"
  [ -n "$row" ] || fail "no 'all' row: $(cat "$1")"
  echo "$row" | awk -v mae="$2" -v geo="$3" '{ if ($2 != 6 || $3 != 6) exit 1; if ($8 > mae || $12 > geo) exit 2 }' ||
    fail "bound missed (faces found MAE... geodesic; want 6 6, mean MAE <= $2, geodesic <= $3): $row"
  echo "$row"
}

case "$case_name" in
  labelled_landmarks)
    "$bin" eval-pose --images "$data" --gt-landmarks --out "$out/poses.csv" --plot "$out/plot.png" > "$out/report"
    check "$out/report" 4.5 8.0
    [ "$(($(wc -l < "$out/poses.csv") - 1))" -eq 6 ] || fail "one CSV row per face"
    [ -s "$out/plot.png" ] || fail "no plot"
    # Candide-3's own landmark positions (the kernel before issue 22) are far worse here:
    # the bound above can fail.
    "$bin" eval-pose --images "$data" --gt-landmarks --geometry candide > "$out/candide"
    all_row "$out/candide" | awk '{ exit !($8 > 5.0) }' || fail "Candide-3 geometry was not worse: $(all_row "$out/candide")"
    # The labels' jaw is a fitted 3D face's (AFLW2000-3D): said so, at a long focal (the
    # crops' own), the pose must be within bounds and differ from the outline reading.
    "$bin" eval-pose --images "$data" --gt-landmarks --focal 1800 --pose-frame ray > "$out/outline"
    "$bin" eval-pose --images "$data" --gt-landmarks --focal 1800 --pose-frame ray --jaw-convention surface > "$out/surface"
    check "$out/surface" 3.0 6.0
    [ "$(all_row "$out/outline")" != "$(all_row "$out/surface")" ] || fail "--jaw-convention surface changed nothing"
    ;;
  own_detector)
    # The four faces with |yaw| < 30 (one of the two turned faces is mis-fitted by the
    # landmark stage, a detector matter, issue 23): at least three found, mean MAE <= 5.0,
    # and better than with Candide-3's own landmark positions.
    "$bin" eval-pose --images "$data" > "$out/report"
    "$bin" eval-pose --images "$data" --geometry candide > "$out/candide"
    row="$(awk '$1 == "[0,30]" { print }' "$out/report")"; old="$(awk '$1 == "[0,30]" { print $8 }' "$out/candide")"
    echo "$row" | awk -v old="$old" '{ exit !($3 >= 3 && $8 <= 5.0 && $8 < old) }' ||
      fail "own detector, |yaw| < 30: $row (Candide-3 geometry: mean MAE $old)"
    echo "$row"
    ;;
  conventions)
    # The same faces with the labels rewritten in facetrack.h's convention give the same geodesic error.
    "$bin" eval-pose --images "$data" --gt-landmarks --frames 3 > "$out/aflw"
    mkdir "$out/ft"; cp "$data"/*.jpg "$data"/*.pts "$out/ft/"
    python3 - "$data/labels.csv" "$out/ft/labels.csv" <<'PY'
import csv, math, sys
import numpy as np
def R(axis, a):
    c, s = math.cos(a), math.sin(a)
    return {0: np.array([[1, 0, 0], [0, c, -s], [0, s, c]]), 1: np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
            2: np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]
rows = list(csv.reader(open(sys.argv[1])))
w = csv.writer(open(sys.argv[2], "w", newline=""))  # CRLF, as Python writes by default
w.writerow(rows[0])
for r in rows[1:]:
    y, p, ro = (math.radians(float(v)) for v in r[1:4])
    m = R(0, -p) @ R(1, -y) @ R(2, -ro)  # the shared data's convention
    # facetrack.h: m = Ry(yaw) Rx(-pitch) Rz(roll)
    b = math.asin(max(-1, min(1, -m[1, 2]))); a = math.atan2(m[0, 2], m[2, 2]); c = math.atan2(m[1, 0], m[1, 1])
    w.writerow([r[0]] + ["%.6f" % math.degrees(v) for v in (a, -b, c)] + r[4:])
PY
    "$bin" eval-pose --images "$out/ft" --gt-landmarks --frames 3 --convention facetrack > "$out/ftc"
    ga="$(all_row "$out/aflw" | awk '{ print $12 }')"; gf="$(all_row "$out/ftc" | awk '{ print $12 }')"
    [ "$ga" = "$gf" ] || fail "geodesic differs between conventions: $ga vs $gf"
    ;;
  bad_input)
    set +e
    "$bin" eval-pose --images "$out/none" > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -ne 0 ] && grep -q "labels.csv" "$out/err" || fail "missing directory: exit $rc, $(cat "$out/err")"
    mkdir "$out/bad"; cp "$data"/*.jpg "$out/bad/"
    awk -F, 'BEGIN { OFS = "," } NR == 3 { $3 = "level" } { print }' "$data/labels.csv" > "$out/bad/labels.csv"
    "$bin" eval-pose --images "$out/bad" > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -ne 0 ] && grep -q "column pitch_deg: 'level' is not a number" "$out/err" || fail "bad cell: $(cat "$out/err")"
    "$bin" eval-pose --images "$data" --convention sideways > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -eq 2 ] || fail "--convention sideways: exit $rc"
    "$bin" eval-pose --images "$data" --fold 7 --folds 5 > /dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "--fold 7 --folds 5: exit $rc"
    "$bin" eval-pose --images "$data" --gt-landmarks --jaw-convention chin > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -eq 2 ] && grep -q "outline or surface" "$out/err" || fail "--jaw-convention chin: exit $rc, $(cat "$out/err")"
    "$bin" eval-pose --images "$data" --jaw-convention surface > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -eq 2 ] && grep -q "for --gt-landmarks" "$out/err" || fail "--jaw-convention without --gt-landmarks: exit $rc"
    set -e
    ;;
  stage_geometry)
    # The landmark stage's near-frontal table (--stage-geometry; shipped by default with the
    # shipped --geometry) changes the own detector's near-frontal poses; a stage table equal to
    # the base one is no change at all; a missing file is an error naming it.
    "$bin" eval-pose --images "$data" --record-landmarks "$out/rec" > "$out/shipped"
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --stage-geometry same > "$out/same"
    row() { awk '$1 == "[0,30]" { print }' "$1"; }
    [ "$(row "$out/shipped")" != "$(row "$out/same")" ] || fail "the shipped stage table changed nothing: $(row "$out/same")"
    "$bin" learn-geometry --images "$data" --out "$out/table.txt" > /dev/null
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --geometry "$out/table.txt" --out "$out/a.csv" > /dev/null
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --geometry "$out/table.txt" \
      --stage-geometry "$out/table.txt" --out "$out/b.csv" > /dev/null
    cmp -s "$out/a.csv" "$out/b.csv" || fail "a stage table equal to the base changed the poses"
    set +e
    "$bin" eval-pose --images "$data" --stage-geometry "$out/none.txt" > /dev/null 2> "$out/err"; rc=$?
    set -e
    [ "$rc" -ne 0 ] && grep -q "none.txt" "$out/err" || fail "missing stage table: exit $rc, $(cat "$out/err")"
    ;;
  learn_pts_dir)
    # learn-geometry --pts-dir: the 2D targets come from another folder (e.g. the landmark
    # model's predictions). A copy of the labelled points gives the same table as the
    # default; the points stretched 1.2 times vertically give another one (a shift alone
    # is absorbed by the per-face fit); a folder without any NAME.pts is an error naming
    # the missing annotations.
    "$bin" learn-geometry --images "$data" --out "$out/labelled.txt" > /dev/null
    mkdir "$out/same" "$out/moved" "$out/empty"; cp "$data"/*.pts "$out/same/"
    for f in "$data"/*.pts; do
      awk 'NF == 2 && $1 ~ /^[0-9.]+$/ { printf "%s %.3f\n", $1, $2 * 1.2; next } { print }' "$f" > "$out/moved/$(basename "$f")"
    done
    "$bin" learn-geometry --images "$data" --pts-dir "$out/same" --out "$out/same.txt" > /dev/null
    "$bin" learn-geometry --images "$data" --pts-dir "$out/moved" --out "$out/moved.txt" > /dev/null
    cmp -s <(grep -v '^#' "$out/labelled.txt") <(grep -v '^#' "$out/same.txt") || fail "--pts-dir with the same points gave another table"
    ! cmp -s <(grep -v '^#' "$out/labelled.txt") <(grep -v '^#' "$out/moved.txt") || fail "--pts-dir with moved points gave the same table"
    set +e
    "$bin" learn-geometry --images "$data" --pts-dir "$out/empty" --out "$out/empty.txt" > /dev/null 2> "$out/err"; rc=$?
    set -e
    [ "$rc" -ne 0 ] && grep -q "2D annotations" "$out/err" || fail "--pts-dir without points: exit $rc, $(cat "$out/err")"
    ;;
  record_replay)
    # --record-landmarks writes what the landmark stage gave on every frame (one NAME.lmk
    # per face, one line per frame); --replay-landmarks feeds it to the stages after the
    # landmark stage and must print the detector run's table (the landmark stage does not
    # depend on the kernel). On the replay, --level-pitch B lowers the pitch of the faces
    # with |yaw| <= 30 by about B and --pose-frame ray moves the estimates by the faces' viewing angle
    # only; bad recordings and option mixes fail with a message.
    "$bin" eval-pose --images "$data" --frames 5 --record-landmarks "$out/rec" > "$out/detector"
    [ "$(ls "$out/rec"/*.lmk | wc -l)" -eq 6 ] || fail "one recording per face: $(ls "$out/rec")"
    for f in "$out/rec"/*.lmk; do [ "$(wc -l < "$f")" -eq 5 ] || fail "$f: not one line per frame"; done
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --out "$out/replay.csv" > "$out/replay"
    cmp -s <(tail -n +2 "$out/detector") <(tail -n +2 "$out/replay") ||
      fail "the replay differs from the detector run: $(cat "$out/detector" "$out/replay")"
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --level-pitch 0 --out "$out/level0.csv" > /dev/null
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --level-pitch 5 --out "$out/level.csv" > /dev/null
    paste -d, "$out/level0.csv" "$out/level.csv" | awk -F, 'NR > 1 && $2 == 1 && $3 * $3 <= 900 { d = $7 - $19; if (d < 4 || d > 6) bad = 1; n++ }
      END { exit !(n >= 2 && !bad) }' || fail "--level-pitch 5 did not lower each found |yaw| <= 30 face's pitch by about 5"
    # --level-gain K adds K x the pitch away from the line of sight to the offset: K = -0.5
    # moves a found near-frontal face's pitch by 0.5 cos^2(yaw) x that pitch, so the move's
    # slope on the pitch is 0.375-0.5 (the kernel's line of sight passes through the head
    # origin, eval-pose's ray through the landmarks' centroid: they differ by a few degrees,
    # which shifts each move but not the slope).
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --pose-frame ray --level-pitch 0 --out "$out/ray0.csv" > /dev/null
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --pose-frame ray --level-pitch 0 --level-gain -0.5 \
      --out "$out/gain.csv" > /dev/null
    paste -d, "$out/ray0.csv" "$out/gain.csv" | awk -F, 'NR > 1 && $2 == 1 && $3 * $3 <= 900 {
        x = $7; y = $19 - $7; n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
      END { if (n < 3) exit 1; slope = (n * sxy - sx * sy) / (n * sxx - sx * sx); exit !(slope >= 0.35 && slope <= 0.55) }' ||
      fail "--level-gain -0.5: the pitch's move is not 0.375-0.5 x the pitch: $(paste -d, "$out/ray0.csv" "$out/gain.csv")"
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" --pose-frame ray > "$out/ray"
    [ "$(all_row "$out/ray" | awk '{ print $3 }')" = "$(all_row "$out/replay" | awk '{ print $3 }')" ] || fail "ray frame: other faces found"
    ! cmp -s <(all_row "$out/ray") <(all_row "$out/replay") || fail "--pose-frame ray changed nothing"
    set +e
    first="$(ls "$out/rec"/*.lmk | head -1)"; echo "1 3.0 4.0" > "$first"
    "$bin" eval-pose --images "$data" --replay-landmarks "$out/rec" > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -ne 0 ] && grep -q "point 0 is not 'x y visible'" "$out/err" || fail "bad recording: exit $rc, $(cat "$out/err")"
    "$bin" eval-pose --images "$data" --gt-landmarks --replay-landmarks "$out/rec" > /dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "--gt-landmarks with --replay-landmarks: exit $rc"
    "$bin" eval-pose --images "$data" --pose-frame sideways > /dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "--pose-frame sideways: exit $rc"
    "$bin" eval-pose --images "$data" --other-folds > /dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "--other-folds without --folds: exit $rc"
    "$bin" eval-pose --images "$data" --level-gain -0.5 > /dev/null 2> "$out/err"; rc=$?
    [ "$rc" -eq 2 ] && grep -q "level-gain needs --level-pitch" "$out/err" || fail "--level-gain alone: exit $rc"
    "$bin" eval-pose --images "$data" --level-pitch 0 --level-gain 3 > /dev/null 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "--level-gain 3: exit $rc"
    set -e
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok $case_name"
