#!/usr/bin/env bash
# Runs an embedded image on QEMU's mps2-an386 (Cortex-M4 with FPU) with
# semihosting, one instruction per nanosecond of virtual time
# (-icount shift=0), and a wall-clock timeout:
#   run_qemu.sh <image.elf> <output file> <timeout seconds> [replay_tool reference.csv [compare options]]
# Fails when QEMU times out or the image exits non-zero; with replay_tool,
# also when the firmware's outputs leave the tolerances (replay_tool compare).
# Exit 77 (skip) only when qemu-system-arm is absent.
set -euo pipefail
elf=$1 out=$2 timeout_s=$3
if ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "run_qemu: qemu-system-arm not found: skipping (scripts/install-deps.sh --embedded installs it)"
  exit 77
fi
if [ ! -f "$elf" ]; then
  echo "run_qemu: $elf does not exist (the embedded_cross_build test builds it)"
  exit 1
fi
set +e
timeout "$timeout_s" qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
  -semihosting-config enable=on,target=native -icount shift=0 -kernel "$elf" >"$out" 2>&1
rc=$?
set -e
if [ $rc -eq 124 ]; then
  tail -n 5 "$out"
  echo "run_qemu: $(basename "$elf") did not finish within ${timeout_s} s"
  exit 1
fi
if [ $rc -ne 0 ]; then
  tail -n 20 "$out"
  echo "run_qemu: $(basename "$elf") exited with status $rc"
  exit 1
fi
if [ $# -ge 5 ]; then
  shift 3
  tool=$1 csv=$2
  shift 2
  "$tool" compare "$csv" "$out" "$@"
else
  cat "$out"
fi
