#!/usr/bin/env bash
# The Python package's test (ctest python_package): builds the package with
# pip, installs it with its test extra into a fresh venv of each interpreter
# and runs tests/python with pytest there, against the C++ values printed by
# the fingersmc_py_reference helper, and run_scenario and sweep against the
# finger_sim and finger_sweep programs of the same tree (their files and
# messages byte for byte). The venvs get the dask and pandas extras and
# matplotlib (docs/examples/fig8.py), so that no test skips for want of them.
#
#   scripts/python-test.sh --source DIR --work DIR --cpp-reference EXE
#                          --finger-sim EXE --finger-sweep EXE
#                          [--python PY]... [--build-each] [--cmake-build DIR]
#
# Interpreters: the machine's python3 (first on PATH) and Debian's
# /usr/bin/python3, each once. The wheel built by the first one is reused
# by an interpreter of the same implementation, ABI (SOABI) and platform,
# since CPython keeps the extension ABI within a minor version; --build-each
# builds one per interpreter anyway. --cmake-build DIR keeps the wheel's
# CMake tree in DIR across runs (scikit-build-core's build-dir), so that a
# rerun recompiles only what changed. Exit status: 0 all passed, 1 a failure,
# 77 (skipped) when an interpreter lacks what scripts/install-deps.sh
# installs and no test failed.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source_dir="" work="" cpp_reference="" finger_sim="" finger_sweep="" build_each=0 cmake_build=""
pythons=()
while [ $# -gt 0 ]; do
  case "$1" in
    --source) source_dir="$2"; shift 2 ;;
    --work) work="$2"; shift 2 ;;
    --cpp-reference) cpp_reference="$2"; shift 2 ;;
    --finger-sim) finger_sim="$2"; shift 2 ;;
    --finger-sweep) finger_sweep="$2"; shift 2 ;;
    --python) pythons+=("$2"); shift 2 ;;
    --build-each) build_each=1; shift ;;
    --cmake-build) cmake_build="$2"; shift 2 ;;
    *) echo "python-test.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [ -z "$source_dir" ] || [ -z "$work" ] || [ -z "$cpp_reference" ] || [ -z "$finger_sim" ] ||
   [ -z "$finger_sweep" ]; then
  echo "usage: python-test.sh --source DIR --work DIR --cpp-reference EXE --finger-sim EXE --finger-sweep EXE" \
       "[--python PY]... [--build-each] [--cmake-build DIR]" >&2
  exit 2
fi
[ ${#pythons[@]} -gt 0 ] || pythons=(python3 /usr/bin/python3)

rm -rf "$work"
mkdir -p "$work"
"$cpp_reference" "$source_dir/data/index_finger_closing.csv" "$source_dir"/tests/reliability/corpus/reference_csv/*.csv \
  >"$work/cpp_reference.json"

skipped=()
failed=0
seen=" "
declare -A wheels=()
for py in "${pythons[@]}"; do
  if ! "$here/python-venv.sh" --check "$py"; then
    skipped+=("$py")
    continue
  fi
  exe="$("$py" -c 'import os, sys; print(os.path.realpath(sys.executable))')"
  case "$seen" in *" $exe "*) continue ;; esac  # python3 may be /usr/bin/python3
  seen="$seen$exe "
  abi="$("$py" -c 'import sys, sysconfig; print(sys.implementation.cache_tag, sysconfig.get_config_var("SOABI"), sysconfig.get_platform())')"
  [ "$build_each" -eq 0 ] || abi="$exe"
  name="$(echo "$exe" | tr -c 'A-Za-z0-9.\n' '_')"
  venv="$work/venv$name"
  echo "== $py ($exe; $abi)"
  "$here/python-venv.sh" "$py" "$venv" "pip>=23"
  start=$SECONDS
  if [ -z "${wheels[$abi]:-}" ]; then
    wheel_dir="$work/wheel$name"
    settings=()
    [ -z "$cmake_build" ] || settings=(--config-settings="build-dir=$cmake_build/$name")
    "$venv/bin/python" -m pip wheel --disable-pip-version-check -q --no-deps "${settings[@]}" -w "$wheel_dir" \
      "$source_dir"
    wheels[$abi]="$(ls "$wheel_dir"/fingersmc-*.whl)"
    echo "python-test.sh: built ${wheels[$abi]##*/} in $((SECONDS - start)) s"
  else
    echo "python-test.sh: reusing ${wheels[$abi]##*/} (same ABI)"
  fi
  "$venv/bin/python" -m pip install --disable-pip-version-check -q "${wheels[$abi]}[test,dask,pandas]" matplotlib
  if ! (cd "$work" && PYTHONDONTWRITEBYTECODE=1 FINGERSMC_SOURCE_DIR="$source_dir" \
        FINGERSMC_CPP_REFERENCE_JSON="$work/cpp_reference.json" FINGERSMC_TEST_EXTRAS=1 \
        FINGERSMC_FINGER_SIM="$finger_sim" FINGERSMC_FINGER_SWEEP="$finger_sweep" \
        "$venv/bin/python" -m pytest -q -p no:cacheprovider "$source_dir/tests/python"); then
    failed=1
  fi
done

if [ "$failed" -ne 0 ]; then exit 1; fi
if [ ${#skipped[@]} -gt 0 ]; then
  echo "python-test.sh: skipped ${skipped[*]} (see above: scripts/install-deps.sh installs what is missing)"
  exit 77
fi
