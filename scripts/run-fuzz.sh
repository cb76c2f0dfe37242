#!/usr/bin/env bash
# Builds fingersmc's libFuzzer targets (clang, ASan + UBSan) and fuzzes each
# for a bounded time from the seed corpus in tests/reliability/corpus/.
#
#   scripts/run-fuzz.sh                       every target, 10 minutes each
#   scripts/run-fuzz.sh --seconds 3600 fuzz_reference_csv
#
# Options:
#   --build-dir DIR   fuzz build tree (default: build-fuzz)
#   --seconds S       fuzzing time per target (default: 600)
#   --jobs N          parallel fuzzing processes per target (default: 1)
#   --cc PATH, --cxx PATH   clang and clang++ (default: clang, clang++)
#   TARGET...         fuzz_reference_csv, fuzz_config_file (default: all)
#
# New interesting inputs go to DIR/corpus/TARGET (the seed corpus in the
# source tree is only read); a crash is saved as DIR/artifacts/TARGET-crash-*
# and makes the script exit 1. Exit 2 for bad arguments.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build_dir="$here/build-fuzz"
seconds=600
jobs=1
cc=clang
cxx=clang++
targets=()
all_targets=(fuzz_reference_csv fuzz_config_file)

die() { echo "run-fuzz.sh: $*" >&2; exit 2; }
need_value() { [ "$#" -ge 2 ] || die "$1 needs a value"; }
is_count() { [[ "$1" =~ ^[1-9][0-9]*$ ]]; }
while [ "$#" -gt 0 ]; do
  case "$1" in
    --build-dir) need_value "$@"; build_dir=$2; shift 2 ;;
    --seconds) need_value "$@"; is_count "$2" || die "--seconds: '$2' is not a positive whole number"; seconds=$2; shift 2 ;;
    --jobs) need_value "$@"; is_count "$2" || die "--jobs: '$2' is not a positive whole number"; jobs=$2; shift 2 ;;
    --cc) need_value "$@"; cc=$2; shift 2 ;;
    --cxx) need_value "$@"; cxx=$2; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) die "unknown option '$1' (see --help)" ;;
    *) targets+=("$1"); shift ;;
  esac
done
if [ "${#targets[@]}" -eq 0 ]; then
  # fuzz_config_file exists once finger_sim's config reader is callable on
  # its own (see tests/reliability.cmake).
  for t in "${all_targets[@]}"; do
    [ -d "$here/tests/reliability/corpus/${t#fuzz_}" ] && targets+=("$t")
  done
fi
for t in "${targets[@]}"; do
  [[ " ${all_targets[*]} " == *" $t "* ]] || die "unknown target '$t' (known: ${all_targets[*]})"
done

mkdir -p "$build_dir"
# Warnings are not errors here: clang warns about other things than the
# gcc build CI checks, and a warning is no reason to skip fuzzing.
cmake -S "$here" -B "$build_dir" -G Ninja \
  -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS=-fsanitize=fuzzer-no-link -DFINGERSMC_SANITIZE=ON -DFINGERSMC_FUZZ=ON \
  -DFINGERSMC_BUILD_SIM=OFF -DFINGERSMC_BUILD_BENCHMARKS=OFF -DFINGERSMC_NESTED_TESTS=OFF \
  -DFINGERSMC_WARNINGS_AS_ERRORS=OFF >"$build_dir/fuzz-configure.log" 2>&1 || {
  cat "$build_dir/fuzz-configure.log" >&2; echo "run-fuzz.sh: configure failed" >&2; exit 1; }
cmake --build "$build_dir" --target "${targets[@]}"

export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
status=0
for t in "${targets[@]}"; do
  seed="$here/tests/reliability/corpus/${t#fuzz_}"
  work="$build_dir/corpus/$t"
  mkdir -p "$work" "$build_dir/artifacts"
  dict=()
  [ -f "$seed.dict" ] && dict=(-dict="$seed.dict")
  echo "run-fuzz.sh: $t for $seconds s (seed corpus $seed, $(ls "$seed" | wc -l) files)"
  log="$build_dir/$t.log"
  # -max_len 16384: room for files with hundreds of rows; -timeout 10: an
  # input that takes 10 s (a hang) is a finding; -rss_limit_mb: likewise.
  fuzz_args=(-max_total_time="$seconds" -max_len=16384 -timeout=10 -rss_limit_mb=2048
             -print_final_stats=1 -artifact_prefix="$build_dir/artifacts/$t-" "${dict[@]}")
  if [ "$jobs" -gt 1 ]; then fuzz_args+=(-fork="$jobs"); fi
  if "$build_dir/bin/$t" "${fuzz_args[@]}" "$work" "$seed" >"$log" 2>&1; then
    runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' | tail -1)
    cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1)
    echo "run-fuzz.sh: $t: no finding in $seconds s, ${runs:-?} inputs run, ${cov:-cov ?}, corpus $(ls "$work" | wc -l) files"
  else
    status=1
    echo "run-fuzz.sh: $t: FINDING (log $log):" >&2
    grep -v '^#' "$log" | tail -60 >&2
    ls "$build_dir/artifacts/$t-"* >&2 2>/dev/null || true
  fi
done
exit "$status"
