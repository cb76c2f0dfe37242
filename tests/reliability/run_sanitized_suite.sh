#!/usr/bin/env bash
# The 'sanitize' test: configures a nested tree of this project
# with AddressSanitizer + UndefinedBehaviorSanitizer, builds it and runs its
# test suite. Fails on a failing test AND on any sanitizer report, even one
# from a process whose non-zero exit a test expected (the bad-input suite
# expects exit 2 from finger_sim, so exit codes alone are not enough): ASan
# and LSan reports go to log files, and the verbose output of every test is
# searched for UBSan's (which gcc's runtime prints to stderr). A probe with
# a known bug checks first that both ways see a report.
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

sanitizer_env() {  # $1: the folder the ASan/LSan reports go to
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1:detect_stack_use_after_return=1:log_path=$1/asan"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
  export LSAN_OPTIONS="log_path=$1/lsan"
}
# What a report looks like in a process's output. With gcc, UBSan linked
# with ASan ignores log_path and prints to stderr, so stderr is searched too.
report_pattern='runtime error:|ERROR: AddressSanitizer|ERROR: LeakSanitizer|SUMMARY: (Address|UndefinedBehavior|Leak)Sanitizer'

# Self-check: a use after free and a signed overflow, built with the same
# flags, must each be reported where this script looks (the ASan log
# folder, the UBSan text on stderr); otherwise "no report" below would prove
# nothing.
probe="$bin/sanitizer-probe"
rm -rf "$probe"
mkdir -p "$probe/logs"
cat >"$probe/probe.cpp" <<'CPP'
#include <climits>
#include <cstring>
int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "heap") == 0) {
    int* p = new int[2];
    delete[] p;
    return p[argc - 2];  // use after free
  }
  int x = INT_MAX - 1;
  x += argc;  // argc == 2: signed overflow
  return x == 0;
}
CPP
"$cxx" -O1 -g -fsanitize=address,undefined -fno-sanitize-recover=all "$probe/probe.cpp" -o "$probe/probe"
sanitizer_env "$probe/logs"
"$probe/probe" heap >/dev/null 2>&1 || true
if [ -z "$(find "$probe/logs" -type f)" ] || ! grep -aqE "$report_pattern" "$probe"/logs/*; then
  echo "sanitize: self-check failed: the use-after-free probe left no ASan report in $probe/logs" >&2
  exit 1
fi
probe_stderr=$("$probe/probe" int 2>&1 >/dev/null || true)
if ! grep -aqE "$report_pattern" <<<"$probe_stderr"; then
  echo "sanitize: self-check failed: the signed-overflow probe printed no UBSan report" >&2
  exit 1
fi
echo "sanitize: self-check passed (the ASan and UBSan probes were reported)"

cmake --build "$bin" -j "$jobs"

logs="$bin/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
sanitizer_env "$logs"
status=0
# Labels excluded on top of FINGERSMC_NESTED_TESTS=OFF, in case an area adds
# a nested or emulator test without the guard. -V: every test's output goes
# to the log, passing tests' too, so that a UBSan report on stderr is seen.
ctest_log="$bin/sanitize-ctest.log"
ctest --test-dir "$bin" -V -j "$jobs" -LE '^(sanitize|fuzz|embedded|packaging)$' >"$ctest_log" 2>&1 || status=$?
grep -aE '^ *[0-9]+/[0-9]+ Test +#|tests passed|tests failed' "$ctest_log" || true

found=0
reports=$(find "$logs" -type f | sort)
if [ -n "$reports" ]; then
  found=1
  echo "sanitize: ASan/LSan reports:" >&2
  for f in $reports; do echo "==== $f" >&2; cat "$f" >&2; done
fi
if grep -aqE "$report_pattern" "$ctest_log"; then
  found=1
  echo "sanitize: sanitizer reports in the test output ($ctest_log):" >&2
  grep -anE -A12 "$report_pattern" "$ctest_log" | head -200 >&2
fi
if [ "$found" -ne 0 ]; then exit 1; fi
if [ "$status" -ne 0 ]; then
  echo "sanitize: the test suite failed under the sanitizers (ctest exit $status); failing tests' output:" >&2
  grep -aE -B2 -A40 '\*\*\*Failed|\*\*\*Timeout|\*\*\*Exception' "$ctest_log" | tail -300 >&2
  exit 1
fi
echo "sanitize: all tests passed with no ASan/UBSan/LSan report"
