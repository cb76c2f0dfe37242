#!/usr/bin/env bash
# Installs the optional peers of the benchmark suite (not run by CI,
# the library and its tests never need them):
#   - MuJoCo 2.2.2 from Debian 12 (libmujoco-dev),
#   - Pinocchio's C++ headers from its PyPI wheel libpinocchio (the C++ part
#     of `pin`), unpacked into <build dir>/peers/pinocchio/cmeel.prefix;
#     Boost headers from Debian (libboost-dev).
# Then configure with -DFINGERSMC_BENCH_PEERS=ON:
#
#   scripts/install-bench-peers.sh build-bench
#   cmake -S . -B build-bench -G Ninja -DCMAKE_BUILD_TYPE=Release \
#         -DFINGERSMC_BUILD_BENCHMARKS=ON -DFINGERSMC_BENCH_PEERS=ON
#   cmake --build build-bench --target fingersmc_bench_peers
set -euo pipefail

build_dir="${1:-build}"
pinocchio_version="4.1.0"  # the version docs/performance.md quotes

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
missing=()
for p in libmujoco-dev libboost-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "install-bench-peers.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -q
  $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

dest="$build_dir/peers/pinocchio"
if [ -f "$dest/cmeel.prefix/include/pinocchio/multibody.hpp" ]; then
  echo "install-bench-peers.sh: Pinocchio headers already in $dest/cmeel.prefix"
  exit 0
fi
# Debian's python3 (PEP 668) refuses `pip install` outside a venv; the
# headers need no install, so download the wheel and unpack it (a zip).
wheels="$build_dir/peers/wheels"
mkdir -p "$wheels" "$dest"
/usr/bin/python3 -m pip download --no-deps --only-binary=:all: -d "$wheels" "libpinocchio==$pinocchio_version"
wheel=$(ls "$wheels"/libpinocchio-"$pinocchio_version"-*.whl | head -n 1)
/usr/bin/python3 -m zipfile -e "$wheel" "$dest"
test -f "$dest/cmeel.prefix/include/pinocchio/multibody.hpp"
echo "install-bench-peers.sh: Pinocchio $pinocchio_version headers in $dest/cmeel.prefix"
