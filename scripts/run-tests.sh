#!/usr/bin/env bash
# Runs every test: the release build's full suite (C, C++, CLI, Python, C#,
# consumer), then the C/C++ tests again under ASan+UBSan, the threading tests
# under TSan, and a bounded libFuzzer run of every fuzz target.
# usage: scripts/run-tests.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build="${1:-build}"
jobs="${JOBS:-2}"
fuzz_seconds="${FT_FUZZ_SECONDS:-20}"
# The sanitizer builds keep -O2 but only line tables (-g1): their reports still
# name file and line, and full debug info was a large share of their compile time.
san_flags=(-DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG")

# Each step prints the seconds since the script started, so a CI log shows
# which stage the run's time went to.
start_s=$SECONDS
step() { printf '\n=== [%ds] %s\n' "$((SECONDS - start_s))" "$*"; }

step "release build: full suite"
ctest --no-tests=error --test-dir "$build" -j"$jobs" --output-on-failure --timeout 900

step "ASan+UBSan build (static library: BUILD_SHARED_LIBS=OFF): C and C++ tests"
cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFT_SANITIZE=address,undefined -DBUILD_SHARED_LIBS=OFF \
      -DFT_BUILD_TOOLS=OFF "${san_flags[@]}" >/dev/null
cmake --build build-asan -j"$jobs"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --no-tests=error --test-dir build-asan -j"$jobs" --output-on-failure -L 'unit|abi' --timeout 900

step "TSan build: threading tests"
cmake -S . -B build-tsan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DFT_SANITIZE=thread \
      -DFT_BUILD_TOOLS=OFF "${san_flags[@]}" >/dev/null
cmake --build build-tsan -j"$jobs" --target tsan_tests
TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/scripts/tsan.supp \
  ctest --no-tests=error --test-dir build-tsan -j"$jobs" --output-on-failure -L tsan --timeout 900

step "libFuzzer (clang): ${fuzz_seconds}s per target"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DFT_BUILD_FUZZERS=ON -DFT_BUILD_TOOLS=OFF -DFT_FUZZ_SECONDS="$fuzz_seconds" "${san_flags[@]}" >/dev/null
cmake --build build-fuzz -j"$jobs" --target fuzz_targets
ctest --no-tests=error --test-dir build-fuzz --output-on-failure -L fuzz

step "all tests passed"
