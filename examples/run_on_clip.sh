#!/usr/bin/env bash
# Runs an example on the first FRAMES frames of a clip and checks it reported
# every one of them: the ctest driver of examples/c and examples/csharp.
# usage: run_on_clip.sh FACETRACK_CLI CLIP FRAMES PATTERN PROGRAM [ARGS...]
#   The frames reach PROGRAM on stdin as a PPM stream (`facetrack decode`);
#   PATTERN (grep -E) must match exactly FRAMES lines of its output.
set -euo pipefail
cli="$1"; clip="$2"; frames="$3"; pattern="$4"; shift 4
log=$(mktemp)
trap 'rm -f "$log"' EXIT
"$cli" decode "$clip" --max-frames "$frames" | "$@" | tee "$log"
got=$(grep -cE "$pattern" "$log" || true)
if [ "$got" -ne "$frames" ]; then
  echo "run_on_clip: expected $frames lines matching '$pattern', got $got" >&2
  exit 1
fi
