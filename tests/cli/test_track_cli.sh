#!/usr/bin/env bash
# End-to-end test of `facetrack track` on a short clip: CSV rows, overlay video
# (read back through the same command), progress/summary, and error exits.
# usage: test_track_cli.sh FACETRACK_BINARY CLIP CASE
set -euo pipefail
bin="$1"; clip="$2"; case_name="$3"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

case "$case_name" in
  csv_and_overlay)
    "$bin" track "$clip" --max-frames 30 --csv "$out/s.csv" --overlay "$out/o.avi" --quiet > "$out/log"
    rows=$(($(wc -l < "$out/s.csv") - 1))
    [ "$rows" -eq 30 ] || fail "expected 30 CSV rows, got $rows"
    head -1 "$out/s.csv" | grep -q '^frame,tracking,yaw,pitch,roll,' || fail "CSV header"
    # frame column counts 1..30
    [ "$(tail -1 "$out/s.csv" | cut -d, -f1)" = "30" ] || fail "last frame index"
    grep -q "^frames 30 " "$out/log" || fail "summary line: $(cat "$out/log")"
    grep -q "latency (capture to state published)" "$out/log" || fail "latency line"
    grep -q "per frame, mean ms: convert" "$out/log" || fail "per-stage line"
    grep -q "overlay: $out/o.avi" "$out/log" || fail "overlay path not reported"
    # The overlay is a real video: the tracker reads 30 frames of the source size back from it.
    "$bin" track "$out/o.avi" --quiet > "$out/log2"
    grep -q "^input: video .* 400x300 " "$out/log2" || fail "overlay size: $(cat "$out/log2")"
    grep -q "^frames 30 " "$out/log2" || fail "overlay frame count: $(cat "$out/log2")"
    ;;
  mp4_overlay)
    "$bin" track "$clip" --max-frames 5 --overlay "$out/o.mp4" --quiet > /dev/null
    [ -s "$out/o.mp4" ] || fail "empty mp4 overlay"
    ;;
  progress_line)
    "$bin" track "$clip" --max-frames 12 2> "$out/err" > /dev/null
    grep -q "frame 11/1337" "$out/err" || fail "progress line: $(cat "$out/err")"
    ;;
  missing_source)
    set +e; "$bin" track "$out/none.mp4" 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 1 ] || fail "exit code $rc"
    grep -q "does not exist" "$out/err" || fail "message: $(cat "$out/err")"
    set +e; "$bin" track /dev/video_facetrack_missing 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 1 ] || fail "camera exit code $rc"
    grep -q "no such camera" "$out/err" || fail "camera message: $(cat "$out/err")"
    ;;
  bad_options)
    set +e; "$bin" track "$clip" --bogus=1 2> /dev/null; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "unknown option exit $rc"
    set +e; "$bin" track 2> /dev/null; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "no source exit $rc"
    set +e; "$bin" track "$clip" --format h264 2> /dev/null; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "bad format exit $rc"
    ;;
  file_frame_times)
    # A file is filtered at its own frame times (the clip is 25 fps), not at the
    # speed it decodes, so two runs give the same states; only the measured
    # latency differs.
    "$bin" track "$clip" --max-frames 60 --csv "$out/a.csv" --quiet > /dev/null
    "$bin" track "$clip" --max-frames 60 --csv "$out/b.csv" --quiet > /dev/null
    col=$(head -1 "$out/a.csv" | tr ',' '\n' | grep -n '^latency_us$' | cut -d: -f1)
    [ -n "$col" ] || fail "no latency_us column"
    cut -d, -f"$col" --complement "$out/a.csv" > "$out/a.cut"
    cut -d, -f"$col" --complement "$out/b.csv" > "$out/b.cut"
    cmp -s "$out/a.cut" "$out/b.cut" || fail "two runs on the same file gave different states"
    ts=$(head -1 "$out/a.csv" | tr ',' '\n' | grep -n '^timestamp_us$' | cut -d: -f1)
    [ "$(sed -n 2p "$out/a.csv" | cut -d, -f"$ts")" = "1" ] || fail "first frame's timestamp"
    [ "$(sed -n 61p "$out/a.csv" | cut -d, -f"$ts")" = "2360001" ] || fail "60th frame's timestamp: $(sed -n 61p "$out/a.csv" | cut -d, -f"$ts")"
    lat=$(sed -n 61p "$out/a.csv" | cut -d, -f"$col")
    [ "$lat" -ge 0 ] && [ "$lat" -lt 10000000 ] || fail "latency $lat us is not a capture-to-state delay"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
