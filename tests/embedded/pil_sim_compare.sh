#!/usr/bin/env bash
# finger_sim --pil against finger_sim --scalar float, the same scenario:
#   pil_sim_compare.sh exact|tolerance <finger_sim> <pil_trace_compare> \
#                      [scenario options...] -- <--pil options...>
# Runs the host's float loop and the firmware's, each to its own trace,
# and compares the traces (pil_trace_compare.cpp). The --pil options come
# last, so that pil_serial.sh can append the pseudo-terminal to them.
set -euo pipefail
mode=$1 sim=$2 compare=$3
shift 3
scenario=()
while [ "$#" -gt 0 ] && [ "$1" != "--" ]; do
  scenario+=("$1")
  shift
done
[ "$#" -gt 0 ] && shift
work=$(mktemp -d "${TMPDIR:-/tmp}/fingersmc-pil-compare.XXXXXX")
trap 'rm -rf "$work"' EXIT
"$sim" --quiet --scalar float --out "$work/host.csv" ${scenario[@]+"${scenario[@]}"}
"$sim" --out "$work/pil.csv" ${scenario[@]+"${scenario[@]}"} "$@"
"$compare" "$mode" "$work/host.csv" "$work/pil.csv"
