#!/usr/bin/env bash
# Builds one downstream firmware project of tests/firmware_consumers/ with
# fingersmc's Cortex-M4F toolchain file, as its user would, and checks it:
#   run_consumer.sh <consumer dir> <build dir> <fingersmc source> [--install <tree> <prefix>] [cmake args...]
# - --install: first installs the cross tree <tree> into a fresh <prefix>
#   (cmake --install), for the find_package consumer,
# - configures (fingersmc as a subproject is checked by
#   check_subproject.cmake, run before its project()) and builds,
# - fails when an image references heap, operator new or exception symbols
#   (cmake/check_firmware_image.cmake, arm-none-eabi-nm),
# - runs each image on QEMU mps2-an386 when qemu-system-arm is there (the
#   image exits 0 when the controller's outputs are sane),
# - fails when installing the consumer installs anything: fingersmc must add
#   no install rules to a parent.
# Exit 77 (ctest SKIP_RETURN_CODE) only when the cross compiler is absent.
set -euo pipefail
consumer=$1 bin=$2 src=$3
shift 3
name=$(basename "$consumer")
for tool in arm-none-eabi-gcc arm-none-eabi-g++ arm-none-eabi-nm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "consumer $name: $tool not found: skipping (scripts/install-deps.sh --embedded installs it)"
    exit 77
  fi
done
mkdir -p "$(dirname "$bin")"
if [ "${1:-}" = "--install" ]; then
  tree=$2 prefix=$3
  shift 3
  rm -rf "$prefix"
  if ! cmake --install "$tree" --prefix "$prefix" >"$bin-install.log" 2>&1; then
    cat "$bin-install.log"
    echo "consumer $name: cmake --install $tree failed (the embedded_cross_build test makes that tree)"
    exit 1
  fi
fi

rm -rf "$bin"
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if ! cmake -S "$consumer" -B "$bin" "${generator[@]}" \
    -DCMAKE_TOOLCHAIN_FILE="$src/cmake/toolchains/arm-none-eabi-cortex-m4f.cmake" \
    -DCMAKE_BUILD_TYPE=Release -DFINGERSMC_SOURCE_DIR="$src" -DBOARD_DIR="$src/cmake/boards/mps2-an386" \
    -DCMAKE_PROJECT_fingersmc_INCLUDE_BEFORE="$src/tests/firmware_consumers/check_subproject.cmake" \
    -DFETCHCONTENT_FULLY_DISCONNECTED=ON \
    -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF "$@" \
    >"$bin-configure.log" 2>&1; then
  cat "$bin-configure.log"
  echo "consumer $name: configure failed (log above: $bin-configure.log)"
  exit 1
fi
grep -E '^-- (fingersmc|consumer)' "$bin-configure.log" | sed "s|^-- |consumer $name: |" || true
if ! cmake --build "$bin" -j2 >"$bin-build.log" 2>&1; then
  cat "$bin-build.log"
  echo "consumer $name: build failed (log above: $bin-build.log)"
  exit 1
fi

mapfile -t images < <(find "$bin" -maxdepth 1 -name '*.elf' | sort)
if [ ${#images[@]} -eq 0 ]; then
  echo "consumer $name: no image was built in $bin"
  exit 1
fi
for elf in "${images[@]}"; do
  cmake -DNM=arm-none-eabi-nm -DIMAGE="$elf" -P "$src/cmake/check_firmware_image.cmake"
  if command -v qemu-system-arm >/dev/null 2>&1; then
    bash "$src/tests/embedded/run_qemu.sh" "$elf" "${elf%.elf}.out" 60
  else
    echo "consumer $name: qemu-system-arm not found: $(basename "$elf") built and checked, not run"
  fi
done

rm -rf "$bin-prefix"
cmake --install "$bin" --prefix "$bin-prefix" >"$bin-consumer-install.log" 2>&1
if [ -d "$bin-prefix" ] && [ -n "$(find "$bin-prefix" -type f)" ]; then
  find "$bin-prefix" -type f | sed 's/^/  /'
  echo "consumer $name: installing the consumer installed files above: fingersmc added install rules to its parent"
  exit 1
fi
echo "consumer $name: ok"
