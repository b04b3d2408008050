#!/usr/bin/env bash
# Compiles the C# binding and its tests with mcs (warnings are errors), then runs
# them with mono against $FACETRACK_LIBRARY (DllImport("facetrack") finds
# libfacetrack.so through LD_LIBRARY_PATH).
# usage: run_csharp_tests.sh BINDING_DIR OUT_DIR MCS MONO
set -euo pipefail
src="$1"; out="$2"; mcs="$3"; mono="$4"
: "${FACETRACK_LIBRARY:?set FACETRACK_LIBRARY to the libfacetrack to test}"
"$mcs" -nologo -warnaserror -out:"$out/FacetrackTests.exe" "$src"/src/*.cs "$src"/tests/*.cs
LD_LIBRARY_PATH="$(dirname "$FACETRACK_LIBRARY")${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" \
  "$mono" --debug "$out/FacetrackTests.exe"
