#!/usr/bin/env bash
# End-to-end test of `facetrack synth` and `facetrack fit`: a short synthetic
# sequence with known truth goes through the fit (ft_push_landmarks), and the
# STATES.csv must have the issue's columns, one row per frame, and a yaw that
# follows the truth; and the options of `facetrack kernel-eval`.
# usage: test_fit_cli.sh FACETRACK_BINARY CASE
set -euo pipefail
bin="$1"; case_name="$2"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# Value of column NAME (by header) in every data row of a CSV.
column() { awk -F, -v name="$2" 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == name) c = i; if (!c) exit 1; next } { print $c }' "$1"; }

case "$case_name" in
  synth_files)
    "$bin" synth --out "$out/lm.csv" --truth "$out/truth.csv" --scenario sweep --noise 1.5 --seed 3
    [ "$(head -1 "$out/lm.csv" | cut -d, -f1-4)" = "frame,timestamp_us,x0,y0" ] || fail "LM.csv header"
    [ "$(head -1 "$out/lm.csv" | awk -F, '{print NF}')" -eq 138 ] || fail "LM.csv columns"
    [ "$(($(wc -l < "$out/lm.csv") - 1))" -eq 600 ] || fail "sweep is 20 s at 30 fps"
    head -1 "$out/truth.csv" | grep -q '^frame,yaw,pitch,roll,tx_mm,ty_mm,tz_mm,' || fail "truth header"
    # Timestamps strictly increase.
    column "$out/lm.csv" timestamp_us | awk 'NR > 1 && $1 <= prev { exit 1 } { prev = $1 }' || fail "timestamps"
    ;;
  fit_follows_truth)
    "$bin" synth --out "$out/lm.csv" --truth "$out/truth.csv" --scenario sweep --noise 1.5 --seed 3
    # The first 8.5 s: the still start and the whole yaw period (+-35 deg).
    head -256 "$out/lm.csv" > "$out/short.csv"
    "$bin" fit --in "$out/short.csv" --out "$out/states.csv" --width 640 --height 480 2> "$out/err"
    grep -q "fit: 255 frames, 255 tracked" "$out/err" || fail "summary: $(cat "$out/err")"
    [ "$(($(wc -l < "$out/states.csv") - 1))" -eq 255 ] || fail "one STATES row per frame"
    header="$(head -1 "$out/states.csv")"
    for c in frame tracking yaw pitch roll tx_mm ty_mm tz_mm yaw_std pitch_std roll_std \
             upper_lip_raiser jaw_drop lip_stretcher brow_lowerer lip_corner_depressor outer_brow_raiser \
             eyes_closed lid_tightener nose_wrinkler lip_presser upper_lid_raiser left_eye_closed right_eye_closed \
             eyelid_left_mm eyelid_right_mm mouth_width_mm mouth_height_mm; do
      echo ",$header," | grep -q ",$c," || fail "STATES.csv lacks column $c"
    done
    column "$out/states.csv" tracking | grep -qv '^2$' && fail "a frame was not tracked (FT_TRACKING_TRACKING = 2)"
    # Fitted yaw against the truth, frame by frame (the fit's frame column is 1-based like LM.csv).
    # fit assumes 0.02 IOD (~2.6 px here) for landmarks of unknown origin, more
    # than the 1.5 px drawn, so it lags more than kernel-eval (docs/kernel.md).
    paste -d, <(column "$out/truth.csv" yaw | head -255) <(column "$out/states.csv" yaw) > "$out/yaw.csv"
    awk -F, '{ e = $1 - $2; if (e < 0) e = -e; s += e; if (e > m) m = e; if ($1 > hi) hi = $1; if ($2 > fhi) fhi = $2; if ($1 < lo) lo = $1; if ($2 < flo) flo = $2 }
             END { printf "yaw MAE %.3f max %.3f truth [%.1f, %.1f] fit [%.1f, %.1f]\n", s / NR, m, lo, hi, flo, fhi;
                   if (s / NR > 1.5 || m > 5.0 || fhi < 33 || flo > -33) exit 1 }' "$out/yaw.csv" || fail "yaw does not follow the truth"
    ;;
  fit_bad_input)
    "$bin" synth --out "$out/lm.csv" --scenario static --noise 1.0 --seed 1
    head -3 "$out/lm.csv" > "$out/two.csv"
    sed -n 3p "$out/lm.csv" >> "$out/two.csv"   # the same timestamp again
    set +e; "$bin" fit --in "$out/two.csv" --out "$out/s.csv" --width 640 --height 480 2> "$out/err"; rc=$?; set -e
    [ "$rc" -ne 0 ] || fail "a repeated timestamp was accepted"
    grep -q "line 4" "$out/err" || fail "message does not name the line: $(cat "$out/err")"
    set +e; "$bin" fit --in "$out/none.csv" --out "$out/s.csv" --width 640 --height 480 2> "$out/err"; rc=$?; set -e
    [ "$rc" -ne 0 ] || fail "a missing input was accepted"
    ;;
  fit_crlf_and_bad_cell)
    # Python's csv module writes CRLF line endings: the same rows must fit the same.
    "$bin" synth --out "$out/lm.csv" --scenario static --noise 1.0 --seed 1
    head -31 "$out/lm.csv" > "$out/lf.csv"
    sed 's/$/\r/' "$out/lf.csv" > "$out/crlf.csv"
    grep -q $'\r$' "$out/crlf.csv" || fail "the CRLF copy has no CR"
    "$bin" fit --in "$out/lf.csv" --out "$out/lf_states.csv" --width 640 --height 480 2> /dev/null
    "$bin" fit --in "$out/crlf.csv" --out "$out/crlf_states.csv" --width 640 --height 480 2> "$out/err" ||
      fail "CRLF refused: $(cat "$out/err")"
    # (all columns but the last, the wall-clock latency)
    cmp -s <(sed "s/,[^,]*$//" "$out/lf_states.csv") <(sed "s/,[^,]*$//" "$out/crlf_states.csv") ||
      fail "CRLF gave other states than LF"
    # A bad cell is reported with its line and column name (x5 is column 13).
    awk -F, 'BEGIN { OFS = "," } NR == 3 { $13 = "oops" } { print }' "$out/lf.csv" > "$out/bad.csv"
    set +e; "$bin" fit --in "$out/bad.csv" --out "$out/s.csv" --width 640 --height 480 2> "$out/err"; rc=$?; set -e
    [ "$rc" -ne 0 ] || fail "a bad cell was accepted"
    grep -q "line 3, column x5: 'oops' is not a number" "$out/err" || fail "bad cell message: $(cat "$out/err")"
    ;;
  fit_jaw_convention)
    # fit --jaw-convention: surface weighs the jaw otherwise (other states), a wrong word is refused.
    "$bin" synth --out "$out/lm.csv" --scenario sweep --noise 1.5 --seed 3
    head -61 "$out/lm.csv" > "$out/short.csv"
    "$bin" fit --in "$out/short.csv" --out "$out/outline.csv" --width 640 --height 480 2> /dev/null
    "$bin" fit --in "$out/short.csv" --out "$out/surface.csv" --width 640 --height 480 --jaw-convention surface 2> "$out/err" ||
      fail "surface refused: $(cat "$out/err")"
    grep -q "fit: 60 frames, 60 tracked" "$out/err" || fail "summary: $(cat "$out/err")"
    cmp -s <(column "$out/outline.csv" yaw) <(column "$out/surface.csv" yaw) && fail "--jaw-convention surface changed nothing"
    set +e; "$bin" fit --in "$out/short.csv" --out "$out/s.csv" --width 640 --height 480 --jaw-convention chin 2> "$out/err"; rc=$?; set -e
    [ "$rc" -ne 0 ] && grep -q "outline or surface" "$out/err" || fail "--jaw-convention chin: exit $rc, $(cat "$out/err")"
    ;;
  kernel_eval_options)
    # --motion picks the models, --config sets KernelConfig fields by name,
    # and the ramp scenario's delay is reported.
    "$bin" kernel-eval --seed 2 --motion cv --config velocity_damping_s=0.5,fade_rates=1 > "$out/eval"
    grep -q '^ramp  *1.5 cv  *2 ' "$out/eval" || fail "no constant-velocity ramp row: $(head -5 "$out/eval")"
    grep -q ' zero ' "$out/eval" && fail "--motion cv ran the zero-order model"
    head -2 "$out/eval" | grep -q 'ramp_ms overshoot' || fail "no ramp columns"
    for bad in bogus=1 velocity_damping_s= velocity_damping_s=x; do
      set +e; "$bin" kernel-eval --seed 2 --config "$bad" > /dev/null 2> "$out/err"; rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "--config $bad: exit $rc"
      grep -q -- "--config" "$out/err" || fail "--config $bad: $(cat "$out/err")"
    done
    set +e; "$bin" kernel-eval --seed 2 --motion sideways > /dev/null 2>&1; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "--motion sideways: exit $rc"
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok $case_name"
