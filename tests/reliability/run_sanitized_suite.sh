#!/usr/bin/env bash
# The 'sanitize' test (issue 5): configures a nested tree of this project
# with AddressSanitizer + UndefinedBehaviorSanitizer, builds it and runs its
# test suite. Fails on a failing test AND on any sanitizer report, even one
# from a process whose non-zero exit a test expected (the bad-input suite
# expects exit 2 from finger_sim, so exit codes alone are not enough): every
# report is written to a log file, and any log file fails the run.
#
#   run_sanitized_suite.sh SOURCE_DIR BINARY_DIR GENERATOR C_COMPILER CXX_COMPILER
set -euo pipefail
if [ "$#" -ne 5 ]; then
  echo "usage: $0 SOURCE_DIR BINARY_DIR GENERATOR C_COMPILER CXX_COMPILER" >&2
  exit 2
fi
src=$1 bin=$2 generator=$3 cc=$4 cxx=$5
jobs=${FINGERSMC_NESTED_JOBS:-2}

# -O1 -g: a quarter less compile time than -O2 and readable stack traces;
# the sanitizers find the same bugs. No benchmarks, no nested trees (no
# recursion into sanitize/fuzz/cross/packaging tests).
mkdir -p "$bin"
cmake -S "$src" -B "$bin" -G "$generator" \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g" \
  -DFINGERSMC_SANITIZE=ON -DFINGERSMC_BUILD_BENCHMARKS=OFF \
  -DFINGERSMC_NESTED_TESTS=OFF -DFINGERSMC_WARNINGS_AS_ERRORS=ON >"$bin/nested-configure.log" 2>&1 || {
  cat "$bin/nested-configure.log"; echo "sanitize: configure of the nested tree failed" >&2; exit 1; }
cmake --build "$bin" -j "$jobs"

logs="$bin/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:log_path=$logs/asan"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$logs/ubsan"
export LSAN_OPTIONS="log_path=$logs/lsan"
status=0
# Labels excluded on top of FINGERSMC_NESTED_TESTS=OFF, in case an area adds
# a nested or emulator test without the guard.
ctest --test-dir "$bin" --output-on-failure -j "$jobs" -LE '^(sanitize|fuzz|embedded|packaging)$' || status=$?

reports=$(find "$logs" -type f | sort)
if [ -n "$reports" ]; then
  echo "sanitize: sanitizer reports found:" >&2
  for f in $reports; do echo "==== $f" >&2; cat "$f" >&2; done
  exit 1
fi
if [ "$status" -ne 0 ]; then
  echo "sanitize: the test suite failed under the sanitizers (ctest exit $status)" >&2
  exit 1
fi
echo "sanitize: all tests passed with no ASan/UBSan/LSan report"
