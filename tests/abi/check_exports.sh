#!/usr/bin/env bash
# Fails when the shared library exports any defined dynamic symbol outside ft_*.
set -euo pipefail
lib="$1"
bad=$(nm -D --defined-only "$lib" | awk '{print $NF}' | grep -v -E '^(ft_|FACETRACK_)' || true)
count=$(nm -D --defined-only "$lib" | awk '{print $NF}' | grep -c '^ft_' || true)
if [ -n "$bad" ]; then
  echo "exported symbols outside ft_*:"; echo "$bad" | head -20; exit 1
fi
if [ "$count" -lt 10 ]; then echo "only $count ft_* symbols exported"; exit 1; fi
echo "ok: $count symbols, all ft_*"
