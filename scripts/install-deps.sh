#!/usr/bin/env bash
# Installs every Debian 12 package that fingersmc's build, tests, plots and
# benchmarks need. Idempotent: apt-get skips what is already installed.
#
#   scripts/install-deps.sh            host build, tests, plots, benchmarks
#   scripts/install-deps.sh --embedded also the Cortex-M4F cross toolchain and
#                                      QEMU (about 2.5 GB)
set -euo pipefail

host_packages=(
  build-essential g++ cmake ninja-build pkg-config git
  libeigen3-dev        # the header-only core's only dependency
  libsundials-dev      # CVODE / ARKODE plant (fingersmc::sim)
  catch2               # Catch2 2.13, the test framework
  libcli11-dev         # finger_sim's command line
  libbenchmark-dev     # Google Benchmark (not timed tests)
  python3 python3-matplotlib python3-numpy  # plots (Debian's /usr/bin/python3)
  python3-venv python3-dev python3-pip  # venvs that build and test the Python package (scripts/python-*.sh)
  clang llvm libclang-rt-14-dev  # libFuzzer and sanitizer runtimes
  clang-format         # the format_check test keeps the tree in .clang-format style
)
embedded_packages=(
  gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi
  binutils-arm-none-eabi qemu-system-arm
)

packages=("${host_packages[@]}")
for arg in "$@"; do
  case "$arg" in
    --embedded) packages+=("${embedded_packages[@]}") ;;
    *) echo "install-deps.sh: unknown argument '$arg' (known: --embedded)" >&2; exit 2 ;;
  esac
done

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps.sh: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps.sh: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -q
$sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
