#!/usr/bin/env bash
# The 'exactness_with_fma' test: configures a nested tree of this project
# for a target with fused multiply-add (x86-64 with AVX2 and FMA, or
# AArch64 as it is), with nothing but the project's defaults otherwise,
# builds the tests that compare two code paths bit for bit and runs them.
# GCC contracts a*b+c into FMA differently in two paths of one expression,
# so these tests hold on such a target only because FINGERSMC_NO_FP_CONTRACT
# is ON by default on a host; this test fails if that default goes. A probe
# checks first that the flags make the compiler fuse at all (otherwise the
# run would prove nothing). Exit 77 (skipped) where the machine cannot run
# FMA code.
#
#   run_fma_exactness.sh SOURCE_DIR BINARY_DIR GENERATOR C_COMPILER CXX_COMPILER
set -euo pipefail
if [ "$#" -ne 5 ]; then
  echo "usage: $0 SOURCE_DIR BINARY_DIR GENERATOR C_COMPILER CXX_COMPILER" >&2
  exit 2
fi
src=$1 bin=$2 generator=$3 cc=$4 cxx=$5
jobs=${FINGERSMC_NESTED_JOBS:-2}

case "$(uname -m)" in
  x86_64)
    for feature in avx2 fma; do
      if ! grep -qw "$feature" /proc/cpuinfo; then
        echo "exactness_with_fma: skipped: this processor has no $feature"
        exit 77
      fi
    done
    flags="-mavx2 -mfma"
    ;;
  aarch64) flags="" ;;  # FMA is part of the architecture, and GCC contracts by default
  *)
    echo "exactness_with_fma: skipped: no FMA target known for $(uname -m)"
    exit 77
    ;;
esac

# The probe: the same compiler and flags must turn a*b+c into one fused
# instruction, or the nested tree would not test what it is meant to.
mkdir -p "$bin"
probe="$bin/fma-probe.cpp"
printf 'double f(double a, double b, double c) { return a * b + c; }\n' >"$probe"
# shellcheck disable=SC2086  # $flags is a list of flags
if ! "$cxx" -std=c++17 -O2 $flags -S -o - "$probe" | grep -qiE 'vfmadd|fmadd'; then
  echo "exactness_with_fma: self-check failed: '$cxx $flags' does not fuse a*b+c" >&2
  exit 1
fi
echo "exactness_with_fma: self-check passed ('$cxx $flags' fuses a*b+c)"

# Release as the README builds; no benchmarks, no nested trees of its own.
# Not -Werror: GCC 12 warns inside Eigen's AVX packet loads (-Warray-bounds
# on a path through a dynamic-size block that it cannot rule out), and the
# warnings of our own code are the plain tree's business.
tests=(test_trig test_float_double test_sliding_mode test_sliding_mode_guard test_scenario)
cmake -S "$src" -B "$bin" -G "$generator" \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_C_FLAGS="$flags" -DCMAKE_CXX_FLAGS="$flags" \
  -DFINGERSMC_BUILD_BENCHMARKS=OFF -DFINGERSMC_NESTED_TESTS=OFF >"$bin/nested-configure.log" 2>&1 || {
  cat "$bin/nested-configure.log"; echo "exactness_with_fma: configure of the nested tree failed" >&2; exit 1; }
cmake --build "$bin" -j "$jobs" --target "${tests[@]}"
pattern="^($(IFS='|'; echo "${tests[*]}"))\$"
ctest --test-dir "$bin" -j "$jobs" -R "$pattern" --output-on-failure
