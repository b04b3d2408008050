#!/usr/bin/env bash
# usage: run_consumer.sh BUILD_DIR CONSUMER_SRC_DIR CMAKE
set -euo pipefail
build="$1"; src="$2"; cmake="$3"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cmake" --install "$build" --prefix "$work/prefix" >/dev/null
"$cmake" -S "$src/app" -B "$work/app" -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
"$cmake" --build "$work/app" >/dev/null
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/app/consumer"
# pkg-config route
libdir=$(ls -d "$work"/prefix/lib*/pkgconfig | head -1)
static=""
ls "$work"/prefix/lib*/libfacetrack.so >/dev/null 2>&1 || static="--static"
cc -std=c99 -Wall -Werror "$src/app/consumer.c" -o "$work/consumer_pc" \
   $(PKG_CONFIG_PATH="$libdir" pkg-config $static --cflags --libs facetrack)
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/consumer_pc"
