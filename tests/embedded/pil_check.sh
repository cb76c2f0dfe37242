#!/usr/bin/env bash
# One processor-in-the-loop run, checked from outside:
#   pil_check.sh <expected status> <regex> <path|nopath> <command...>
# Runs the command (nopath: with a PATH that holds no qemu-system-arm) with
# TMPDIR set to a fresh directory, so that the QEMU it starts has its
# socket there, and passes when the command exits with the expected status;
# for a fault (status > 0) writes exactly one line to stderr and that line
# matches the regex; for success (status 0) writes nothing to stderr and
# its output matches the regex; and in both cases no process whose command
# line names the directory is left running (pgrep -f) and QEMU's private
# directory is gone.
set -euo pipefail
expected=$1 regex=$2 path_mode=$3
shift 3
work=$(mktemp -d "${TMPDIR:-/tmp}/fingersmc-pil-check.XXXXXX")
trap 'rm -rf "$work"' EXIT
env_args=(TMPDIR="$work")
if [ "$path_mode" = nopath ]; then env_args+=(PATH="$work/no-such-dir"); fi
set +e
timeout 120 env "${env_args[@]}" "$@" >"$work/stdout" 2>"$work/stderr"
rc=$?
set -e
status=0
lines=$(wc -l <"$work/stderr")
checked="$work/stderr" want_lines=1
if [ "$expected" -eq 0 ]; then checked="$work/stdout" want_lines=0; fi
sed 's/^/  stdout: /' "$work/stdout"
if [ "$rc" -ne "$expected" ]; then
  echo "pil_check: exit status $rc, expected $expected"
  status=1
fi
if [ "$lines" -ne "$want_lines" ]; then
  echo "pil_check: $lines lines on stderr, expected $want_lines"
  status=1
fi
if ! grep -Eq -- "$regex" "$checked"; then
  echo "pil_check: $(basename "$checked") does not match '$regex'"
  status=1
fi
sed 's/^/  stderr: /' "$work/stderr"
if pgrep -f "$work" >/dev/null; then
  echo "pil_check: a process is left running:"
  pgrep -af "$work" || true
  for pid in $(pgrep -f "$work"); do kill -KILL "$pid" 2>/dev/null || true; done
  status=1
fi
leftover=$(find "$work" -mindepth 1 -maxdepth 1 -name 'fingersmc-pil-*' | head -n 1)
if [ -n "$leftover" ]; then
  echo "pil_check: the private directory $leftover is left behind"
  status=1
fi
exit $status
