#!/usr/bin/env bash
# One failing finger_sim --pil run, for pil_check.sh:
#   pil_sim_fault.sh [--no-qemu-on-path] [--kill-qemu-after S] <finger_sim> <options...>
# Runs finger_sim with --out in a fresh folder under $TMPDIR (pil_check.sh
# gives each test its own), passes its stderr and exit status through, and
# adds a second line to stderr (so that pil_check.sh fails) when the failed
# run left a file there: a failed run must leave no partial trace.
# --no-qemu-on-path: finger_sim's PATH holds no qemu-system-arm.
# --kill-qemu-after S: kills the QEMU that finger_sim started (found by the
# private socket folder under $TMPDIR on its command line) S seconds after
# it appeared.
set -euo pipefail
path_env=() kill_after=""
while [ "$#" -gt 0 ]; do
  case $1 in
    --no-qemu-on-path) path_env=(PATH="${TMPDIR:-/tmp}/no-such-dir"); shift ;;
    --kill-qemu-after) kill_after=$2; shift 2 ;;
    *) break ;;
  esac
done
sim=$1
shift
out=$(mktemp -d "${TMPDIR:-/tmp}/trace.XXXXXX")
set +e
env ${path_env[@]+"${path_env[@]}"} "$sim" --out "$out/trace.csv" "$@" &
sim_pid=$!
if [ -n "$kill_after" ]; then
  pattern="qemu-system-arm.*${TMPDIR:-/tmp}/fingersmc-pil-"
  for _ in $(seq 1 400); do
    qemu=$(pgrep -f "$pattern" | head -n 1)
    [ -n "$qemu" ] && break
    sleep 0.025
  done
  sleep "$kill_after"
  [ -n "$qemu" ] && kill -KILL "$qemu" 2>/dev/null
fi
wait "$sim_pid"
rc=$?
set -e
if [ "$rc" -ne 0 ] && [ -n "$(ls -A "$out")" ]; then
  echo "pil_sim_fault: the failed run left $(ls -A "$out") in the --out folder" >&2
fi
rm -rf "$out"
exit "$rc"
