#!/usr/bin/env bash
# Cross-compiles the processor-in-the-loop firmware (apps/pil_firmware) for
# the Cortex-M4F in a nested tree and checks it:
#   pil_cross_build.sh <fingersmc source> <nested build dir>
# - fails when an image references malloc, operator new or exceptions
#   (arm-none-eabi-nm on the final ELF, the list of cross_build.sh),
# - prints flash and RAM (arm-none-eabi-size).
# Exit 77 (ctest SKIP_RETURN_CODE) only when the cross compiler is absent.
set -euo pipefail
src=$1 bin=$2

for tool in arm-none-eabi-gcc arm-none-eabi-g++ arm-none-eabi-nm arm-none-eabi-size; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "pil_cross_build: $tool not found: skipping (scripts/install-deps.sh --embedded installs it)"
    exit 77
  fi
done
mkdir -p "$bin"
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if ! cmake -S "$src/apps/pil_firmware" -B "$bin" "${generator[@]}" \
    -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DFINGERSMC_SOURCE_DIR="$src" >"$bin/configure.log" 2>&1; then
  cat "$bin/configure.log"
  echo "pil_cross_build: configuring the PIL firmware failed (log above: $bin/configure.log)"
  exit 1
fi
if ! cmake --build "$bin" -j2 >"$bin/build.log" 2>&1; then
  cat "$bin/build.log"
  echo "pil_cross_build: building the PIL firmware failed (log above: $bin/build.log)"
  exit 1
fi

forbidden='^(malloc|_malloc_r|calloc|_calloc_r|realloc|_realloc_r|free|_free_r|_sbrk|_sbrk_r|_Znwj.*|_Znaj.*|__cxa_throw|__cxa_allocate_exception|__cxa_begin_catch|__gxx_personality_v0)$'
status=0
images=("$bin/pil_firmware.elf" "$bin/pil_firmware_exact.elf" "$bin/pil_firmware_reset_test.elf")
for elf in "${images[@]}"; do
  name=$(basename "$elf")
  if [ ! -f "$elf" ]; then
    echo "pil_cross_build: $name was not built"
    status=1
    continue
  fi
  bad=$(arm-none-eabi-nm "$elf" | awk '{print $NF}' | grep -E "$forbidden" || true)
  if [ -n "$bad" ]; then
    echo "pil_cross_build: $name references forbidden symbols (heap, operator new or exceptions):"
    echo "$bad" | sed 's/^/  /'
    status=1
  fi
  read -r text data bss _ < <(arm-none-eabi-size "$elf" | tail -n 1)
  printf 'pil_cross_build: %-28s flash %7d B (text %d + data %d), RAM %6d B (data %d + bss %d), no heap\n' \
    "$name" $((text + data)) "$text" "$data" $((data + bss)) "$data" "$bss"
done
exit $status
