#!/bin/sh
# Reprints every figure of docs/kernel.md, each after the command that makes it.
# usage: bench/kernel/kernel.sh [BUILD_DIR]   (default: build; run from the project root)
set -e
BUILD=${1:-build}
FT="$BUILD/tools/facetrack"
run() { echo; echo "\$ $*"; "$@"; }

# Synthetic protocol (640x480, face ~200 px, 30 fps), default filter, seeds 1-8
# (held out: the filter was tuned on seeds 9-24): per-seed rows (with the frame
# on which the shape registered), mean and worst seed, and the issue 4 targets.
run "$FT" kernel-eval --seeds 1-8
# The tuning seeds.
run "$FT" kernel-eval --seeds 9-24
# Jitter/lag trade-off of both motion models over their process noise, with and
# without the manoeuvre gate (tuning seeds).
run "$FT" kernel-eval --tradeoff --seeds 9-24
run "$FT" kernel-eval --tradeoff --seeds 9-24 --gate 0
# The constant-velocity model's settings before 4c53a21 (docs/kernel.md,
# "Constant velocity"), over the same range, and each new piece put back alone.
OLD_CV=velocity_damping_s=0.5,cv_pose_noise_fraction=0.1,fade_rates=1,maneuver_rate_boost=0,rotation_accel_deg=0.05
run "$FT" kernel-eval --tradeoff --seeds 9-24 --motion cv --config $OLD_CV
run "$FT" kernel-eval --tradeoff --seeds 9-24 --motion cv --config $OLD_CV --gate 0
for setting in velocity_damping_s=0.5 fade_rates=1 maneuver_rate_boost=0 rate_boost_needs_repeat=0 \
               cv_pose_noise_fraction=0.1 rotation_accel_deg=0.05 $OLD_CV; do
  echo; echo "\$ $FT kernel-eval --seeds 9-24 --motion cv --config $setting  (1.5 px mean/max rows)"
  "$FT" kernel-eval --seeds 9-24 --motion cv --config $setting | grep -E "^(static|ramp|sweep|step) +1.5 cv +(mean|max)"
done
# The still head's pitch bias with a longer registration (300 frames, no convergence test).
run "$FT" kernel-eval --seeds 9-24 --motion zero --config registration_frames=300,registration_shrink_tolerance=-10
# The paper's filter (alternating block updates, fixed fading memory), same seeds.
run "$FT" kernel-eval --seeds 1-8 --paper-filter
# Each default change alone: the alternating updates with the new noise and gate,
# the joint update with the paper's noise and no gate, the new noise without the gate.
run "$FT" kernel-eval --seeds 1-8 --update alternating
run "$FT" kernel-eval --seeds 1-8 --paper-filter --update joint
run "$FT" kernel-eval --seeds 1-8 --gate 0
# Noise drawn from the landmark model's measured residuals (the tracker's R).
run "$FT" kernel-eval --seeds 1-8 --residual-noise models/landmarks68.ftlm
# Table 3 on the 300-W *train* ground truth (where the mouth corners were
# chosen, docs/kernel.md "Table 3"): the corner blend W and the far corner's
# slide K chosen together on the even half, then both halves with the choice
# and with the previous (0.3, 0.6); f201e8e's slide range at W = 0.3.
TRAIN=../shared/data/faces300w/train
for wk in 0.3:0.4 0.3:0.6 0.3:0.8 0.325:0.7 0.325:0.8 0.35:0.4 0.35:0.6 0.35:0.7 0.35:0.8 0.35:0.9 0.35:1.0 \
          0.375:0.8 0.375:0.9 0.4:0.4 0.4:0.6 0.4:0.8 0.4:0.9 0.4:1.0 0.45:0.4 0.45:0.6 0.45:0.8; do
  config=mouth_corner_blend=${wk%:*},mouth_corner_far_slide=${wk#*:}
  echo "even half, $config: $("$FT" kernel-eval --faces $TRAIN --every 2 --offset 0 --config $config | head -1)"
done
run "$FT" kernel-eval --faces $TRAIN --every 2 --offset 1
run "$FT" kernel-eval --faces $TRAIN --every 2 --offset 1 --config mouth_corner_blend=0.3,mouth_corner_far_slide=0.6
run "$FT" kernel-eval --faces $TRAIN
for k in 0 0.5 0.6 0.7; do
  run "$FT" kernel-eval --faces $TRAIN --config mouth_corner_blend=0.3,mouth_corner_far_slide=$k
done
# The paper's Table 3 on the 300-W test ground truth, both filters.
run "$FT" kernel-eval --faces ../shared/data/faces300w/test --poses "$BUILD/kernel_300w_poses.csv"
echo "per-face poses and signed errors (fit - annotation): $BUILD/kernel_300w_poses.csv"
awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) if ($i == "mouth_w_err_px") c = i; next } { s += $c; ++n }
         END { printf "mouth width signed mean error %+.2f px over %d faces\n", s / n, n }' "$BUILD/kernel_300w_poses.csv"
run "$FT" kernel-eval --faces ../shared/data/faces300w/test --paper-filter
# The previous protocol: 1 px for every face.
run "$FT" kernel-eval --faces ../shared/data/faces300w/test --sigma-px 1
run "$FT" kernel-eval --faces ../shared/data/faces300w/test --sigma-px 1 --paper-filter

# facetrack fit on a synthetic sweep (its default noise model: 0.02 IOD per landmark).
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
for seed in 1 2 3; do
  "$FT" synth --out "$tmp/lm.csv" --truth "$tmp/truth.csv" --scenario sweep --noise 1.5 --seed $seed
  "$FT" fit --in "$tmp/lm.csv" --out "$tmp/states.csv" --width 640 --height 480 2> /dev/null
  echo "fit, sweep seed $seed: $(paste -d, "$tmp/truth.csv" "$tmp/states.csv" | awk -F, '
    NR == 1 { for (i = 1; i <= NF; ++i) { if ($i == "yaw") y[++n] = i; if ($i == "pitch") p[++m] = i; if ($i == "roll") r[++k] = i }; next }
    NR > 11 { for (a = 0; a < 3; ++a) { c = a == 0 ? y[1] : a == 1 ? p[1] : r[1]; d = a == 0 ? y[2] : a == 1 ? p[2] : r[2];
                                        e = $c - $d; s[a] += e < 0 ? -e : e }; ++rows }
    END { printf "MAE yaw %.3f pitch %.3f roll %.3f deg over frames >= 10", s[0] / rows, s[1] / rows, s[2] / rows }')"
done
