#!/usr/bin/env bash
# The serial-port path of the processor-in-the-loop link on QEMU:
#   pil_serial.sh [--as-pil] <image.elf> <command...>
# Starts QEMU with UART0 on a pseudo-terminal (-serial pty), reads the
# terminal's path from QEMU's start-up message, and runs the command with
# "--serial <pty>" appended (with --as-pil: "--pil serial:<pty>", as
# finger_sim takes it), as it would run against a board's USB serial
# port. QEMU is killed and reaped on every exit path.
# Exit 77 (skip) only when qemu-system-arm is absent.
set -euo pipefail
as_pil=0
if [ "${1:-}" = --as-pil ]; then
  as_pil=1
  shift
fi
image=$1
shift
if ! command -v qemu-system-arm >/dev/null 2>&1; then
  echo "pil_serial: qemu-system-arm not found: skipping (scripts/install-deps.sh --embedded installs it)"
  exit 77
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/fingersmc-pil-serial.XXXXXX")
qemu_pid=""
cleanup() {
  if [ -n "$qemu_pid" ]; then
    kill -KILL "$qemu_pid" 2>/dev/null || true
    wait "$qemu_pid" 2>/dev/null || true
  fi
  rm -rf "$work"
}
trap cleanup EXIT
qemu-system-arm -M mps2-an386 -nographic -monitor none -icount shift=0 \
  -semihosting-config enable=on,target=native -serial pty -kernel "$image" \
  </dev/null >"$work/qemu.log" 2>&1 &
qemu_pid=$!
pty=""
for _ in $(seq 1 200); do
  pty=$(sed -n 's/.*char device redirected to \(\/dev\/pts\/[0-9]*\).*/\1/p' "$work/qemu.log" | head -n 1)
  [ -n "$pty" ] && break
  if ! kill -0 "$qemu_pid" 2>/dev/null; then break; fi
  sleep 0.05
done
if [ -z "$pty" ]; then
  cat "$work/qemu.log"
  echo "pil_serial: QEMU did not report its pseudo-terminal"
  exit 1
fi
echo "pil_serial: QEMU's UART0 is $pty"
if [ "$as_pil" -eq 1 ]; then
  "$@" --pil "serial:$pty"
else
  "$@" --serial "$pty"
fi
