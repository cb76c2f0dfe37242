#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""Wall time and samples per second of finger_sim --pil qemu, whole runs
(QEMU's start-up, the handshake and the trace included), for one or more
variants (a finger_sim and a firmware image each) run alternately, so that
a shared machine's load falls on all of them alike. A measurement, not a
test (docs/embedded.md, "Speed", quotes it with the command); it also
checks that every variant wrote the same trace.

    apps/benchmarks/bench_pil.py --variant new=build/bin/finger_sim:build/tests/pil-cm4/pil_firmware.elf
        [--variant old=OTHER_FINGER_SIM:OTHER_IMAGE] [--runs 7] [-- FINGER_SIM_OPTIONS...]
"""

import argparse
import filecmp
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time


def parse_variant(text):
    name, sep, rest = text.partition("=")
    program, sep2, image = rest.partition(":")
    if not sep or not sep2 or not name or not program or not image:
        raise argparse.ArgumentTypeError(f"expected NAME=FINGER_SIM:IMAGE, got '{text}'")
    return name, program, image


def children_cpu_s():
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime, r.ru_stime


def one_run(program, image, extra, out):
    """(wall s, user s, system s) of one run; QEMU's time is in the
    children's, since finger_sim waits for it."""
    u0, s0 = children_cpu_s()
    t0 = time.perf_counter()
    subprocess.run([program, "--pil", "qemu", "--pil-image", image, "--quiet", "--out", out] + extra,
                   check=True)
    wall = time.perf_counter() - t0
    u1, s1 = children_cpu_s()
    return wall, u1 - u0, s1 - s0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variant", type=parse_variant, action="append", required=True,
                        metavar="NAME=FINGER_SIM:IMAGE", help="a finger_sim and the image it runs")
    parser.add_argument("--runs", type=int, default=7, help="runs of each variant")
    parser.add_argument("extra", nargs="*", help="more finger_sim options (after --)")
    args = parser.parse_args()
    if args.runs < 1:
        parser.error("--runs must be at least 1")

    with tempfile.TemporaryDirectory() as tmp:
        results = {name: [] for name, _, _ in args.variant}
        traces = {name: os.path.join(tmp, name + ".csv") for name, _, _ in args.variant}
        for _ in range(args.runs):
            for name, program, image in args.variant:
                results[name].append(one_run(program, image, args.extra, traces[name]))
        with open(next(iter(traces.values()))) as f:
            samples = sum(1 for _ in f) - 1
        first = next(iter(traces))
        same = all(filecmp.cmp(traces[first], traces[n], shallow=False) for n in traces)

    print(f"load average {os.getloadavg()[0]:.2f}, {args.runs} alternated runs each, {samples} samples a run")
    for name, runs in results.items():
        walls = sorted(r[0] for r in runs)
        median = statistics.median(walls)
        mid = sorted(runs)[len(runs) // 2]
        print(f"{name}: median {median:.2f} s wall ({walls[0]:.2f}-{walls[-1]:.2f} s), "
              f"{samples / median:.0f} samples/s, a middle run {mid[1]:.2f} s user + {mid[2]:.2f} s system")
    print("traces: identical" if same else "traces: DIFFER")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
