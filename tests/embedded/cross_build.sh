#!/usr/bin/env bash
# Cross-compiles the embedded images for the Cortex-M4F (issue 3, issue 7)
# in a nested tree and checks them:
#   cross_build.sh <fingersmc source> <nested build dir> <replay_tool|-> <reference.csv>
# - generates the replay data with replay_tool (skipped when it is "-"),
# - configures tests/embedded/firmware with the toolchain file and builds,
# - fails when a linked image references malloc, operator new, exceptions
#   or the C++ runtime's throw/allocate (arm-none-eabi-nm on the final ELF),
# - builds replay.elf a second time without FMA contraction (tree-exact),
#   for the bit-equality replay,
# - prints flash and RAM (arm-none-eabi-size).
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
  replay_args=(-DREPLAY_DATA="$bin/replay_data.cpp")
fi

generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
build_tree() {  # <tree> <target or all> <extra cmake args...>
  local tree=$1 target=$2
  shift 2
  if ! cmake -S "$src/tests/embedded/firmware" -B "$bin/$tree" "${generator[@]}" \
      -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake" \
      -DCMAKE_BUILD_TYPE=Release -DFINGERSMC_SOURCE_DIR="$src" "${replay_args[@]}" "$@" \
      >"$bin/$tree-configure.log" 2>&1; then
    cat "$bin/$tree-configure.log"
    echo "cross_build: configuring the Cortex-M4F tree $tree failed (log above: $bin/$tree-configure.log)"
    exit 1
  fi
  if ! cmake --build "$bin/$tree" -j2 --target "$target" >"$bin/$tree-build.log" 2>&1; then
    cat "$bin/$tree-build.log"
    echo "cross_build: building the Cortex-M4F tree $tree failed (log above: $bin/$tree-build.log)"
    exit 1
  fi
}
build_tree tree all
if [ "$replay_tool" != "-" ]; then build_tree tree-exact replay -DFINGERSMC_FIRMWARE_NO_FP_CONTRACT=ON; fi

# Symbols no image may reference (defined or undefined): the heap, operator
# new/new[] (size_t is unsigned int on ARM: _Znwj, _Znaj, and their
# nothrow/aligned variants share these prefixes), exception throwing and
# allocation, and the C++ runtime's personality routine.
forbidden='^(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|free|_free_r|_sbrk|_sbrk_r|_Znwj.*|_Znaj.*|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality_v0)$'
status=0
images=("$bin/tree/firmware_loop.elf")
if [ "$replay_tool" != "-" ]; then images+=("$bin/tree/replay.elf" "$bin/tree-exact/replay.elf"); fi
for elf in "${images[@]}"; do
  name=$(basename "$(dirname "$elf")")/$(basename "$elf")
  if [ ! -f "$elf" ]; then
    echo "cross_build: $name was not built"
    status=1
    continue
  fi
  bad=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -E "$forbidden" || true)
  if [ -n "$bad" ]; then
    echo "cross_build: $name references forbidden symbols (heap, operator new or exceptions):"
    echo "$bad" | sed 's/^/  /'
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
