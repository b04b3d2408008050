#!/usr/bin/env bash
# One prediction pool of a cross-validation run: each fold's model
# (MODEL_PREFIX_fJ.ftlm) fits that fold's held-out faces (KIND photo:
# CV_DIR/heldout_fJ) or their webcam-like copies (KIND webcam: CV_DIR/webcam_fJ)
# with `EXE landmarks --min-confidence 0 OPTION...`, into PRED_PREFIX_fJ, and the
# predictions are linked into POOL.
#   bench/landmarks/cv_fit_pool.sh CV_DIR KIND "FOLDS" EXE MODEL_PREFIX PRED_PREFIX POOL [OPTION...]
set -euo pipefail
cv_dir="$1"; kind="$2"; folds="$3"; exe="$4"; model_prefix="$5"; pred_prefix="$6"; pool="$7"; shift 7
rm -rf "$pool" && mkdir -p "$pool"
for j in $folds; do
  faces="$cv_dir/heldout_f$j"
  if [ "$kind" = webcam ]; then faces="$cv_dir/webcam_f$j"; fi
  pred="${pred_prefix}_f$j"
  rm -rf "$pred"
  "$exe" landmarks --min-confidence 0 "$@" --model "${model_prefix}_f$j.ftlm" --out "$pred" "$faces" 2> /dev/null
  for p in "$(cd "$pred" && pwd)"/*.pts; do
    if [ -e "$p" ]; then ln -s "$p" "$pool/"; fi
  done
done
