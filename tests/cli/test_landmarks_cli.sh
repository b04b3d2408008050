#!/usr/bin/env bash
# End-to-end test of `facetrack landmarks` and `facetrack eval-landmarks` on the
# bundled test face: the .pts contract (300-W format, 1-based, one file per face),
# --tilted on an upright face, images without a face or unreadable, and the
# evaluator's counting of misses and malformed predictions, the reports of
# `facetrack bench-landmarks`, and `facetrack eval-turns` on two warped turns.
# usage: test_landmarks_cli.sh FACETRACK_BINARY TEST_DATA_DIR CASE
set -euo pipefail
bin="$1"; data="$2"; case_name="$3"
out="$(mktemp -d)"; trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
face="$data/lfpw_image_0001"

case "$case_name" in
  writes_pts)
    mkdir "$out/in"
    cp "$face.jpg" "$out/in/a.jpg"
    "$bin" landmarks --out "$out/pred" "$out/in" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    [ -s "$out/pred/a.pts" ] || fail "no a.pts"
    head -3 "$out/pred/a.pts" | grep -q "^n_points: *68" || fail "header: $(head -3 "$out/pred/a.pts")"
    [ "$(sed -n '/{/,/}/p' "$out/pred/a.pts" | grep -c '^[0-9.-]* [0-9.-]*$')" -eq 68 ] || fail "not 68 point rows"
    # Evaluated against the annotation, the detector + SDM lands on the face.
    cp "$face.pts" "$out/in/a.pts"
    "$bin" eval-landmarks --pred "$out/pred" --gt "$out/in" --plot "$out/ced.png" > "$out/eval"
    grep -q "^faces 1  predicted 1  missed 0" "$out/eval" || fail "eval: $(cat "$out/eval")"
    nme=$(sed -n 's/^mean NME \([0-9.]*\)%.*/\1/p' "$out/eval")
    awk -v e="$nme" 'BEGIN { exit !(e < 8.0) }' || fail "NME $nme% on the bundled face"
    [ -s "$out/ced.png" ] || fail "no CED plot"
    ;;
  upright_face_same_with_and_without_tilted_search)
    # The tilted search runs only when no upright box gives an accepted fit: on
    # an upright face --tilted 0 and the default write the same landmarks.
    mkdir "$out/in"
    cp "$face.jpg" "$out/in/a.jpg"
    "$bin" landmarks --out "$out/default" "$out/in" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    "$bin" landmarks --tilted 0 --out "$out/upright" "$out/in" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    [ -s "$out/default/a.pts" ] || fail "no a.pts"
    cmp -s "$out/default/a.pts" "$out/upright/a.pts" || fail "--tilted 0 changed an upright face's landmarks"
    ;;
  no_face_and_unreadable)
    mkdir "$out/in"
    python3 - "$out/in/blank.png" <<'PY' 2>/dev/null || printf 'P5\n320 240\n255\n' > "$out/in/blank.pgm"
import sys, zlib, struct
w, h = 320, 240
raw = b''.join(b'\x00' + b'\x80' * w for _ in range(h))
def chunk(t, d): return struct.pack('>I', len(d)) + t + d + struct.pack('>I', zlib.crc32(t + d) & 0xffffffff)
png = b'\x89PNG\r\n\x1a\n' + chunk(b'IHDR', struct.pack('>IIBBBBB', w, h, 8, 0, 0, 0, 0)) + chunk(b'IDAT', zlib.compress(raw)) + chunk(b'IEND', b'')
open(sys.argv[1], 'wb').write(png)
PY
    echo "not an image" > "$out/in/broken.jpg"
    cp "$face.jpg" "$out/in/a.jpg"
    set +e; "$bin" landmarks --out "$out/pred" "$out/in" 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 1 ] || fail "an unreadable image must give exit 1, got $rc"
    grep -q "broken.jpg: unreadable image" "$out/err" || fail "unreadable message: $(cat "$out/err")"
    grep -q "blank.*: no face" "$out/err" || fail "no-face message: $(cat "$out/err")"
    [ -s "$out/pred/a.pts" ] || fail "the readable face was not written"
    [ ! -e "$out/pred/blank.pts" ] && [ ! -e "$out/pred/broken.pts" ] || fail "a file for an image without a face"
    [ "$(ls "$out/pred" | wc -l)" -eq 1 ] || fail "stray files: $(ls "$out/pred")"
    ;;
  bench_landmarks_reports)
    # The benchmark on one annotated face: its accuracy and timing lines, and
    # per stage the steps of the features with a time each; a missing data
    # directory is refused with a message.
    mkdir "$out/in"
    cp "$face.jpg" "$out/in/a.jpg"
    cp "$face.pts" "$out/in/a.pts"
    "$bin" bench-landmarks --data "$out/in" --repeat 1 > "$out/bench" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    grep -q "^faces  *1 " "$out/bench" || fail "faces line: $(cat "$out/bench")"
    for line in "regression ms/face" "detection-mode ms/face" "tracking-mode ms/face"; do
      ms=$(sed -n "s|^$line  *\([0-9.]*\) .*|\1|p" "$out/bench")
      awk -v t="$ms" 'BEGIN { exit !(t > 0 && t < 50) }' || fail "$line: '$ms'"
    done
    steps=$(grep -c "^stage [0-9]  spans [0-9.]*  warp [0-9.]*  planes [0-9.]*  descriptors [0-9.]*$" "$out/bench")
    [ "$steps" -eq 4 ] || fail "per-stage step lines: $steps of 4: $(cat "$out/bench")"
    set +e; "$bin" bench-landmarks --data "$out/missing" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -ne 0 ] || fail "a missing data directory must fail"
    grep -q "not a directory" "$out/err" || fail "message: $(cat "$out/err")"
    ;;
  eval_counts_misses)
    mkdir "$out/gt" "$out/pred"
    for n in a b c; do cp "$face.pts" "$out/gt/$n.pts"; done
    cp "$face.pts" "$out/pred/a.pts"                          # perfect
    sed 's/^n_points: *68/n_points: 67/' "$face.pts" > "$out/pred/b.pts"  # wrong point count
    "$bin" eval-landmarks --pred "$out/pred" --gt "$out/gt" > "$out/eval" 2> "$out/err"
    grep -q "^faces 3  predicted 1  missed 2" "$out/eval" || fail "eval: $(cat "$out/eval")"
    grep -q "mean NME 0.00%" "$out/eval" || fail "perfect prediction: $(cat "$out/eval")"
    grep -q "failure rate @0.08 66.67%" "$out/eval" || fail "misses are failures: $(cat "$out/eval")"
    grep -q "b.pts.*counted as a miss" "$out/err" || fail "malformed prediction message: $(cat "$out/err")"
    grep -q "by region, mean NME:  jaw 0.00%  brows 0.00%  nose 0.00%  eyes 0.00%  mouth 0.00%" "$out/eval" \
      || fail "regions: $(cat "$out/eval")"
    # A prediction moved 2 px right: the NME is 2 px over the normalising distance, per convention.
    awk '/^[0-9.-]+ [0-9.-]+$/ { printf "%.3f %s\n", $1 + 2, $2; next } { print }' "$face.pts" > "$out/pred/c.pts"
    "$bin" eval-landmarks --pred "$out/pred" --gt "$out/gt" > "$out/outer" 2> /dev/null
    "$bin" eval-landmarks --pred "$out/pred" --gt "$out/gt" --norm pupils > "$out/pupils" 2> /dev/null
    python3 - "$face.pts" "$out/outer" "$out/pupils" <<'PY' || fail "normalisation: $(cat "$out/outer" "$out/pupils")"
import re, sys
pts = [tuple(map(float, l.split())) for l in open(sys.argv[1]) if re.match(r"^[0-9.-]+ [0-9.-]+$", l.strip())]
dist = lambda a, b: ((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5
centre = lambda i: (sum(p[0] for p in pts[i:i + 6]) / 6, sum(p[1] for p in pts[i:i + 6]) / 6)
for path, norm in ((sys.argv[2], dist(pts[36], pts[45])), (sys.argv[3], dist(centre(36), centre(42)))):
    mean = float(re.search(r"mean NME ([0-9.]+)%", open(path).read()).group(1))
    expected = 100 * (0 + 2 / norm) / 2  # faces a (perfect) and c (2 px off)
    assert abs(mean - expected) < 0.006, (path, mean, expected)
PY
    set +e; "$bin" eval-landmarks --pred "$out/pred" --gt "$out/gt" --norm box 2> /dev/null; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "--norm box exit $rc"
    set +e; "$bin" eval-landmarks --pred "$out/pred" --gt "$out/none" 2> "$out/err2"; rc=$?; set -e
    [ "$rc" -ne 0 ] || fail "a missing --gt directory must fail"
    grep -q "not a directory" "$out/err2" || fail "message: $(cat "$out/err2")"
    ;;
  unknown_options)
    # A mistyped option is an error (exit 2, named on stderr), whichever way its value is given.
    for cmd in "train --data $data --stage 5" "train --data $data --stage=5" "landmarks --out $out/p --mirro 0 $face.png" \
               "eval-landmarks --pred $out --gt $out --plott x.png" "train --data $data --help=1"; do
      set +e; "$bin" $cmd > /dev/null 2> "$out/err"; rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "'$cmd' exit $rc"
      grep -q "unknown option\|takes no value" "$out/err" || fail "'$cmd' message: $(cat "$out/err")"
    done
    [ ! -e "$out/p" ] || fail "nothing is written after a usage error"
    set +e; "$bin" train --data "$data" --descriptor surf > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "sift or rootsift" "$out/err" || fail "--descriptor surf: exit $rc, $(cat "$out/err")"
    set +e; "$bin" landmarks --out "$out/p" --mirror-stages 0 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "mirror-stages must be at least 1" "$out/err" || fail "--mirror-stages 0: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/p" ] || fail "nothing is written after --mirror-stages 0"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --lead-points 30,8 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "lead-points wants ascending" "$out/err" || fail "--lead-points 30,8: exit $rc, $(cat "$out/err")"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --lead-iod 20 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "need --lead-points" "$out/err" || fail "--lead-iod alone: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/m.ftlm" ] || fail "no model is written after a --lead-points usage error"
    set +e; "$bin" landmarks --out "$out/p" --lead-stages -1 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "lead-stages must be 0 or more" "$out/err" || fail "--lead-stages -1: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/p" ] || fail "nothing is written after --lead-stages -1"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --prior-every-stage > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "needs --shape-prior" "$out/err" || fail "--prior-every-stage alone: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/m.ftlm" ] || fail "no model is written after a usage error"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --photometric 1.5 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "share between 0 and 1" "$out/err" || fail "--photometric 1.5: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/m.ftlm" ] || fail "no model is written after --photometric 1.5"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --confidence-ridge 0 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "confidence-ridge wants a positive" "$out/err" || fail "--confidence-ridge 0: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/m.ftlm" ] || fail "no model is written after --confidence-ridge 0"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --confidence-yaw 90 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "confidence-yaw needs --one-view" "$out/err" || fail "--confidence-yaw alone: exit $rc, $(cat "$out/err")"
    set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --one-view --confidence-yaw 120 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "confidence-yaw wants degrees in 0..99" "$out/err" || fail "--confidence-yaw 120: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/m.ftlm" ] || fail "no model is written after a --confidence-yaw usage error"
    for w in zz_aflw_ =0.5 zz_aflw_=0 zz_aflw_=x zz_aflw_=101; do
      set +e; "$bin" train --data "$data" --out "$out/m.ftlm" --face-weight "$w" > /dev/null 2> "$out/err"; rc=$?; set -e
      [ "$rc" -eq 2 ] && grep -q "face-weight wants" "$out/err" || fail "--face-weight $w: exit $rc, $(cat "$out/err")"
    done
    [ ! -e "$out/m.ftlm" ] || fail "no model is written after a --face-weight usage error"
    set +e; "$bin" landmarks --out "$out/p" --cnn-refine 11 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "cnn-refine must be in 0..10" "$out/err" || fail "--cnn-refine 11: exit $rc, $(cat "$out/err")"
    set +e; "$bin" landmarks --out "$out/p" --hold 2 --track-refine -1 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "track-refine must be in 0..10" "$out/err" || fail "--track-refine -1: exit $rc, $(cat "$out/err")"
    set +e; "$bin" landmarks --out "$out/p" --cnn-refine 3 --cnn-refine-confirm 3 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "cnn-refine-confirm takes 0, 1 or 2" "$out/err" || fail "--cnn-refine-confirm 3: exit $rc, $(cat "$out/err")"
    set +e; "$bin" landmarks --out "$out/p" --cnn-roll 95 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "cnn-roll must be in 0..90 degrees" "$out/err" || fail "--cnn-roll 95: exit $rc, $(cat "$out/err")"
    set +e; "$bin" landmarks --out "$out/p" --cnn-colour 3 "$face.png" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "cnn-colour must be 0, 1 or 2" "$out/err" || fail "--cnn-colour 3: exit $rc, $(cat "$out/err")"
    [ ! -e "$out/p" ] || fail "nothing is written after a --cnn-refine / --track-refine / --cnn-roll / --cnn-colour usage error"
    ;;
  faces_per_image)
    # --faces N: the test face beside its mirror image gives one face by default and
    # both with --faces 3, one in each half (the second search runs with the first
    # face filled in); out of 1..8 it is a usage error that writes nothing.
    mkdir "$out/in"
    "$bin" decode "$face.jpg" --gray > "$out/one.pgm"
    python3 - "$out/one.pgm" "$out/in/two.pgm" <<'PY'
import sys
import numpy as np
magic, w, h, top, pixels = open(sys.argv[1], "rb").read().split(maxsplit=4)
img = np.frombuffer(pixels[:int(w) * int(h)], np.uint8).reshape(int(h), int(w))
two = np.hstack([img, img[:, ::-1]])
open(sys.argv[2], "wb").write(b"P5 %d %d 255\n" % (two.shape[1], two.shape[0]) + two.tobytes())
PY
    "$bin" landmarks --out "$out/one" "$out/in" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    [ "$(ls "$out/one")" = "two.pts" ] || fail "default wrote: $(ls "$out/one")"
    "$bin" landmarks --faces 3 --out "$out/all" "$out/in" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    [ "$(ls "$out/all" | tr '\n' ' ')" = "two.face2.pts two.pts " ] || fail "--faces 3 wrote: $(ls "$out/all")"
    cmp -s "$out/one/two.pts" "$out/all/two.pts" || fail "--faces changed the first face"
    mean_x() { sed -n '/{/,/}/p' "$1" | awk 'NF == 2 { s += $1; n++ } END { print s / n }'; }
    x1=$(mean_x "$out/all/two.pts"); x2=$(mean_x "$out/all/two.face2.pts")
    awk -v a="$x1" -v b="$x2" 'BEGIN { exit !((a < 448) != (b < 448)) }' || fail "both faces in one half: x $x1, $x2"
    for n in 0 9; do
      set +e; "$bin" landmarks --faces $n --out "$out/bad" "$out/in" > /dev/null 2> "$out/err"; rc=$?; set -e
      [ "$rc" -eq 2 ] && grep -q "faces must be in 1..8" "$out/err" || fail "--faces $n: exit $rc, $(cat "$out/err")"
    done
    [ ! -e "$out/bad" ] || fail "a --faces usage error wrote output"
    ;;
  nearer_face)
    # --nearer-face 1: a photo with the turned test face (yaw about 61) at the right and the
    # frontal one at 0.4 of its size in the corner. By default the upright search's find,
    # the small frontal face, is the face; with the option the CNN's larger turned one is.
    # A value other than 0 or 1 is a usage error.
    mkdir "$out/in"
    "$bin" decode "$face.jpg" --gray > "$out/small.pgm"
    "$bin" decode "$data/aflw_image02615.jpg" --gray > "$out/big.pgm"
    python3 - "$out/small.pgm" "$out/big.pgm" "$out/in/two.pgm" <<'PY'
import sys
import numpy as np
def read(path):
    magic, w, h, top, pixels = open(path, "rb").read().split(maxsplit=4)
    return np.frombuffer(pixels[:int(w) * int(h)], np.uint8).reshape(int(h), int(w))
small, big = read(sys.argv[1]), read(sys.argv[2])
two = np.full((big.shape[0], big.shape[1] + 190), 128, np.uint8)
two[:, 190:] = big
rows = (np.arange(int(small.shape[0] * 0.4)) / 0.4).astype(int)  # 0.4 of the size, nearest pixel
cols = (np.arange(int(small.shape[1] * 0.4)) / 0.4).astype(int)
corner = small[rows][:, cols]
two[5:5 + corner.shape[0], 5:5 + corner.shape[1]] = corner
open(sys.argv[3], "wb").write(b"P5 %d %d 255\n" % (two.shape[1], two.shape[0]) + two.tobytes())
PY
    "$bin" landmarks --out "$out/first" --views "$out/first.csv" "$out/in" 2> "$out/err" || fail "exit $?: $(cat "$out/err")"
    grep -q "^two,frontal," "$out/first.csv" || fail "default: $(cat "$out/first.csv")"
    "$bin" landmarks --nearer-face 1 --out "$out/near" --views "$out/near.csv" "$out/in" 2> "$out/err" ||
      fail "exit $?: $(cat "$out/err")"
    grep -q "^two,nose_left," "$out/near.csv" || fail "--nearer-face 1: $(cat "$out/near.csv")"
    set +e; "$bin" landmarks --nearer-face 2 --out "$out/bad" "$out/in" > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "nearer-face takes 0 or 1" "$out/err" || fail "--nearer-face 2: exit $rc, $(cat "$out/err")"
    ;;
  hold_and_lose)
    # --hold: the turned test face (yaw about 61) and the frontal one are found by the
    # default pipeline, tracked 10 frames on their photos and kept; --lose-on: tracked
    # on a face-free image next, neither is kept there. Usage errors write nothing.
    mkdir "$out/in" "$out/free"
    cp "$face.jpg" "$out/in/a.jpg"
    cp "$data/aflw_image02615.jpg" "$out/in/b.jpg"
    python3 -c "import sys; sys.stdout.buffer.write(b'P5 320 240 255\n' + bytes(range(256)) * 300)" > "$out/free/gradient.pgm"
    "$bin" landmarks --out "$out/pred" --hold 10 --lose-on "$out/free" --views "$out/views.csv" "$out/in" 2> "$out/err" \
      || fail "exit $?: $(cat "$out/err")"
    grep -q "^held 10 tracking frames: 2 of 2 found faces (frontal 1 of 1, profile 1 of 1)" "$out/err" || fail "held: $(cat "$out/err")"
    grep -q "^kept on a face-free image: 0 of 2 held faces" "$out/err" || fail "face-free: $(cat "$out/err")"
    grep -q "^b,nose_left,[0-9.]*,[0-9.]*,10$" "$out/views.csv" || fail "views: $(cat "$out/views.csv")"
    for bad in "--hold -1" "--hold 5 --keep-confidence 2" "--lose-on $out/free"; do
      # shellcheck disable=SC2086
      set +e; "$bin" landmarks --out "$out/p" $bad "$out/in" > /dev/null 2> "$out/err"; rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "'$bad': exit $rc, $(cat "$out/err")"
    done
    [ ! -e "$out/p" ] || fail "nothing is written after a usage error"
    ;;
  eval_turns)
    # facetrack eval-turns on the two labelled faces turned 20-30 degrees (tests/data/aflw2000):
    # each warped out to about 60 degrees and back to about 5, one degree a frame; both must be
    # found, kept on every frame, handed to a profile view at the far end and back.
    "$bin" eval-turns --images "$data/aflw2000" --from-yaw 20 --to-yaw 30 --csv "$out/frames.csv" > "$out/report" 2> "$out/err" ||
      fail "exit $?: $(cat "$out/err")"
    grep -q "^faces 2, found within the search cycle 2 " "$out/report" || fail "$(cat "$out/report")"
    grep -Eq "^frames tracked after that ([0-9]+) of \1 \(100.0%\); faces never lost 2 " "$out/report" || fail "$(cat "$out/report")"
    grep -q "^faces handed over between the views 2 " "$out/report" || fail "$(cat "$out/report")"
    [ "$(($(wc -l < "$out/frames.csv") - 1))" -eq 232 ] || fail "one CSV row per frame (2 x 116)"
    set +e; "$bin" eval-turns --images "$data/aflw2000" --from-yaw 40 --to-yaw 20 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "--from-yaw above --to-yaw: exit $rc"
    set +e; "$bin" eval-turns --images "$data/aflw2000" --nearer-face 3 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] && grep -q "nearer-face takes 0 or 1" "$out/err" || fail "--nearer-face 3: exit $rc, $(cat "$out/err")"
    ;;
  turn_stills)
    # facetrack turn-stills: the labelled faces turned 25-65 degrees, each written turned 15 further
    # with its hand points carried (both files and a turned.csv row per face, the yaw moved by 15
    # with its sign); the turned points stay near the face's own and are not the same; bad options exit 2.
    "$bin" turn-stills --images "$data/aflw2000" --out "$out/t" --from-yaw 25 --to-yaw 65 --by 15 2> "$out/err" ||
      fail "exit $?: $(cat "$out/err")"
    rows=$(($(wc -l < "$out/t/turned.csv") - 1))
    [ "$rows" -ge 2 ] || fail "expected at least 2 turned faces: $(cat "$out/t/turned.csv")"
    [ "$(find "$out/t" -name '*_t15.jpg' | wc -l)" -eq "$rows" ] || fail "one image per row"
    [ "$(find "$out/t" -name '*_t15.pts' | wc -l)" -eq "$rows" ] || fail "one .pts per row"
    python3 - "$data/aflw2000" "$out/t" <<'PY' || fail "turned points or yaw wrong"
import csv, sys
from pathlib import Path
def pts(p):
    lines = Path(p).read_text().split("\n"); s = lines.index("{") + 1
    return [tuple(float(v) for v in l.split()[:2]) for l in lines[s:s + 68]]
src, out = Path(sys.argv[1]), Path(sys.argv[2])
labels = {r["name"]: float(r["yaw_deg"]) for r in csv.DictReader(open(src / "labels.csv"))}
for r in csv.DictReader(open(out / "turned.csv")):
    y0, y1 = labels[r["source"]], float(r["yaw_deg"])
    assert 25 <= abs(y0) <= 65 and abs(abs(y1) - abs(y0) - 15) < 1e-3 and (y0 > 0) == (y1 > 0), r
    a, b = pts(src / (r["source"] + ".pts")), pts(out / (r["name"] + ".pts"))
    moved = [((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2) ** 0.5 for p, q in zip(a, b)]
    assert 1.0 < max(moved) < 100.0, (r, max(moved))
PY
    set +e; "$bin" turn-stills --images "$data/aflw2000" --out "$out/t2" --by 0 > /dev/null 2> "$out/err"; rc=$?; set -e
    [ "$rc" -eq 2 ] || fail "--by 0: exit $rc"
    # --nod 10: each face within 0-30 degrees of yaw written nodded up (_u10, pitch + 10) and down
    # (_d10, pitch - 10), the yaw kept; --nod with --by, or out of 1..45, exits 2.
    "$bin" turn-stills --images "$data/aflw2000" --out "$out/n" --nod 10 2> "$out/err" || fail "--nod: exit $?: $(cat "$out/err")"
    python3 - "$data/aflw2000" "$out/n" <<'PY' || fail "nodded copies or angles wrong"
import csv, sys
from pathlib import Path
src, out = Path(sys.argv[1]), Path(sys.argv[2])
labels = {r["name"]: r for r in csv.DictReader(open(src / "labels.csv"))}
rows = list(csv.DictReader(open(out / "turned.csv")))
sources = {n for n, r in labels.items() if abs(float(r["yaw_deg"])) <= 30}
assert {r["source"] for r in rows} == sources and len(rows) == 2 * len(sources), rows
for r in rows:
    l = labels[r["source"]]
    sense = 1 if r["name"].endswith("_u10") else -1
    assert r["name"] == r["source"] + ("_u10" if sense > 0 else "_d10"), r
    assert abs(float(r["pitch_deg"]) - float(l["pitch_deg"]) - 10 * sense) < 1e-3 and abs(float(r["yaw_deg"]) - float(l["yaw_deg"])) < 1e-3, r
    assert (out / (r["name"] + ".jpg")).exists() and (out / (r["name"] + ".pts")).exists(), r
PY
    for bad in "--nod 0" "--nod 46" "--nod 10 --by 15"; do
      set +e; "$bin" turn-stills --images "$data/aflw2000" --out "$out/t3" $bad > /dev/null 2> "$out/err"; rc=$?; set -e
      [ "$rc" -eq 2 ] || fail "$bad: exit $rc"
    done
    ;;
  *) fail "unknown case $case_name" ;;
esac
echo "ok: $case_name"
