#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Checks that fingersmc_bench_peers records each peer it times once.

Runs the binary briefly with JSON output and fails (one line, exit 1) when
its output says that a context entry could not be added, or when the JSON's
context "peers" does not name each expected peer exactly once.

    check_peer_context.py BENCH_PEERS --expect Pinocchio --expect MuJoCo
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("bench", help="the fingersmc_bench_peers binary")
    ap.add_argument("--expect", action="append", default=[], help="a peer's name (without its version)")
    a = ap.parse_args()
    # The JSON goes to a file: the agreement lines of the start-up check go
    # to stdout with the console report.
    fd, out = tempfile.mkstemp(suffix=".json")
    os.close(fd)
    try:
        p = subprocess.run([a.bench, "--benchmark_filter=BM_fingersmc_massMatrix", "--benchmark_min_time=0.001",
                            f"--benchmark_out={out}", "--benchmark_out_format=json"],
                           capture_output=True, text=True, timeout=300)
        with open(out) as f:
            doc = json.load(f) if p.returncode == 0 else {}
    finally:
        os.unlink(out)
    if p.returncode != 0:
        print(f"check_peer_context.py: {a.bench} exited {p.returncode}: {p.stderr.strip()[-200:]}")
        return 1
    if "Failed to add custom context" in p.stdout + p.stderr:
        print("check_peer_context.py: the benchmark added a context key twice: "
              + next(ln for ln in (p.stdout + p.stderr).splitlines() if "Failed to add" in ln))
        return 1
    peers = doc.get("context", {}).get("peers", "")
    names = [n.strip() for n in peers.split(",") if n.strip()]
    for want in a.expect:
        hits = [n for n in names if n.split()[0] == want]
        if len(hits) != 1:
            print(f"check_peer_context.py: context 'peers' is {peers!r}: expected {want} once, found {len(hits)}")
            return 1
    if len(names) != len(a.expect):
        print(f"check_peer_context.py: context 'peers' is {peers!r}: expected only {', '.join(a.expect)}")
        return 1
    print(f"peers: {peers}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
