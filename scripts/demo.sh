#!/usr/bin/env bash
# Runs the tracker on the bundled sample video and says where the output went.
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
echo "demo: the tracking pipeline (landmarks, 3D kernel, overlay) is not built yet;"
echo "      the library, its C ABI and frame conversion are. Run 'make test' to check them."
