#!/usr/bin/env bash
# End-to-end test of `facetrack eval-blinks` on a tiny clip in the ZJU format made
# from two labelled test frames (tests/data/zju_000001M_FNN_{open,shut}.png): the
# frame map repeats them into 40 tag frames with two one-frame blinks; and its
# error exits.
# usage: test_eval_blinks_cli.sh FACETRACK_BINARY TEST_DATA_DIR CASE
set -euo pipefail
bin="$1"; data="$2"; case_name="$3"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

make_clip() {  # $1 = directory
  { "$bin" decode "$data/zju_000001M_FNN_open.png"; "$bin" decode "$data/zju_000001M_FNN_shut.png"; } \
    | "$bin" encode "$1/000001M_FNN.avi" --fps 30 > /dev/null
  echo "tag_frame,decoded_index" > "$1/000001M_FNN.frames.csv"
  echo "frame,blink_id,left_closed,right_closed,left_visible,right_visible,nonfrontal" > "$1/000001M_FNN.labels.csv"
  for f in $(seq 1 40); do
    shut=0; id=-1
    if [ "$f" -eq 22 ]; then shut=1; id=0; fi
    if [ "$f" -eq 33 ]; then shut=1; id=1; fi
    echo "$f,$shut" >> "$1/000001M_FNN.frames.csv"
    echo "$f,$id,$shut,$shut,1,1,0" >> "$1/000001M_FNN.labels.csv"
  done
}

case "$case_name" in
  two_blinks)
    make_clip "$out"
    "$bin" eval-blinks "$out" --frames-csv "$out/frames.csv" > "$out/log" || fail "exit $?: $(cat "$out/log")"
    grep -q "^eval-blinks .*: 1 clips, score closure" "$out/log" || fail "header: $(cat "$out/log")"
    grep -q "^all  clips  1 frames    40 tracked 100.0%  AUC 1.000  best lag +0" "$out/log" || fail "AUC/lag: $(cat "$out/log")"
    grep -q "events 2 labelled 2 detected 2 matched: P/R/F1 1.000 / 1.000 / 1.000" "$out/log" || fail "events: $(cat "$out/log")"
    grep -q "eye_closed_now equals closure >= 0.60 on 80 of 80" "$out/log" || fail "state check: $(cat "$out/log")"
    [ "$(wc -l < "$out/frames.csv")" -eq 81 ] || fail "frames csv rows"
    ;;
  bad_input)
    set +e
    "$bin" eval-blinks "$out/missing" > "$out/log" 2>&1; rc=$?
    [ "$rc" -eq 1 ] && grep -q "no directory" "$out/log" || fail "missing dir: rc $rc $(cat "$out/log")"
    "$bin" eval-blinks "$out" > "$out/log" 2>&1; rc=$?
    [ "$rc" -eq 1 ] && grep -q "no CLIP.labels.csv" "$out/log" || fail "empty dir: rc $rc $(cat "$out/log")"
    make_clip "$out"
    rm "$out/000001M_FNN.avi"
    "$bin" eval-blinks "$out" > "$out/log" 2>&1; rc=$?
    [ "$rc" -eq 1 ] && grep -q "cannot decode" "$out/log" || fail "missing avi: rc $rc $(cat "$out/log")"
    "$bin" eval-blinks "$out" --score nonsense > "$out/log" 2>&1; rc=$?
    [ "$rc" -eq 2 ] || fail "bad --score: rc $rc"
    "$bin" eval-blinks "$out" --folds 5 > "$out/log" 2>&1; rc=$?
    [ "$rc" -ne 0 ] || fail "--folds with one subject must fail"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok $case_name"
