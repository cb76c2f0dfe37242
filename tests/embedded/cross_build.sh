#!/usr/bin/env bash
# Cross-compiles fingersmc itself, the top-level project, for the Cortex-M4F
# with cmake/toolchains/arm-none-eabi-cortex-m4f.cmake, as a firmware
# developer would, and checks the board images it builds:
#   cross_build.sh <fingersmc source> <build dir> <replay_tool|-> <reference.csv>
# - generates the replay data with replay_tool (skipped when it is "-": then
#   the tree builds no replay.elf),
# - configures <build dir>/tree, fails when it looked for any package but
#   Eigen (SUNDIALS, CLI11, Catch2, Google Benchmark, Python: host only),
#   and builds everything: fingersmc::c and the board images, each checked
#   after its link for heap, new and exception symbols,
# - builds replay.elf a second time without FMA contraction (tree-exact),
#   for the bit-equality replay,
# - checks every image again (cmake/check_firmware_image.cmake) and prints
#   flash and RAM (arm-none-eabi-size).
# Exit 77 (ctest SKIP_RETURN_CODE) only when the cross compiler is absent.
set -euo pipefail
src=$1 bin=$2 replay_tool=$3 csv=$4

for tool in arm-none-eabi-gcc arm-none-eabi-g++ arm-none-eabi-nm arm-none-eabi-size; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "cross_build: $tool not found: skipping (scripts/install-deps.sh --embedded installs it)"
    exit 77
  fi
done
mkdir -p "$bin"

replay_args=()
if [ "$replay_tool" != "-" ]; then
  "$replay_tool" generate "$csv" "$bin/replay_data.cpp"
  replay_args=(-DFINGERSMC_REPLAY_DATA="$bin/replay_data.cpp")
fi

generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
build_tree() {  # <tree> <target or all> <extra cmake args...>
  local tree=$1 target=$2
  shift 2
  if ! cmake -S "$src" -B "$bin/$tree" "${generator[@]}" \
      -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake" \
      -DCMAKE_BUILD_TYPE=Release -DFINGERSMC_WARNINGS_AS_ERRORS=ON "${replay_args[@]}" "$@" \
      >"$bin/$tree-configure.log" 2>&1; then
    cat "$bin/$tree-configure.log"
    echo "cross_build: configuring the Cortex-M4F tree $tree failed (log above: $bin/$tree-configure.log)"
    exit 1
  fi
  grep -E '^-- fingersmc: ' "$bin/$tree-configure.log" | sed "s|^-- |cross_build: $tree: |"
  if ! cmake --build "$bin/$tree" -j2 --target "$target" >"$bin/$tree-build.log" 2>&1; then
    cat "$bin/$tree-build.log"
    echo "cross_build: building the Cortex-M4F tree $tree failed (log above: $bin/$tree-build.log)"
    exit 1
  fi
}
build_tree tree all
# Nothing of the host stack may be looked for in a cross configure: the only
# package there is Eigen (header-only). Every find_package leaves a <Pkg>_DIR
# entry in the cache, found or not; FindPython3 leaves Python3_* entries.
looked_for=$(grep -oE '^[A-Za-z0-9_]+_DIR:PATH=|^Python3?_[A-Z_]+:' "$bin/tree/CMakeCache.txt" |
  sed -E 's/_DIR:PATH=$//; s/:$//' | grep -vx 'Eigen3' || true)
if [ -n "$looked_for" ]; then
  echo "cross_build: the cross configure looked for host packages: $(echo "$looked_for" | tr '\n' ' ')"
  exit 1
fi
if [ "$replay_tool" != "-" ]; then build_tree tree-exact replay -DFINGERSMC_NO_FP_CONTRACT=ON; fi

# The images the tree lists (tests/embedded/firmware/CMakeLists.txt keeps
# the one list), plus the exact replay.
mapfile -t images <"$bin/tree/firmware_images.txt"
if [ "$replay_tool" != "-" ]; then images+=("$bin/tree-exact/bin/replay.elf"); fi
status=0
for elf in "${images[@]}"; do
  name=$(basename "$(dirname "$(dirname "$elf")")")/$(basename "$elf")
  if [ ! -f "$elf" ]; then
    echo "cross_build: $name was not built"
    status=1
    continue
  fi
  if ! cmake -DNM=arm-none-eabi-nm -DIMAGE="$elf" -P "$src/cmake/check_firmware_image.cmake" 2>&1; then
    status=1
  fi
  # Flash = .text + .data (its initial values); RAM = .data + .bss (the
  # 16 KiB stack reserved by the linker script is not included).
  read -r text data bss _ < <(arm-none-eabi-size "$elf" | tail -n 1)
  printf 'cross_build: %-18s flash %7d B (text %d + data %d), RAM %6d B (data %d + bss %d), no heap\n' \
    "$name" $((text + data)) "$text" "$data" $((data + bss)) "$data" "$bss"
done
arm-none-eabi-size "${images[@]}"
exit $status
