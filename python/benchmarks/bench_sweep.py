# SPDX-License-Identifier: BSD-3-Clause
"""Runs per second of fingersmc.sweep on a 2-worker Dask LocalCluster (one
thread each, bound to 127.0.0.1) against finger_sweep --threads 2, the
same sweep (runs, seed, run window), interleaved, medians of --repeat. A
measurement, not a test (docs/performance.md, section "Python", quotes it
with the command); it also checks the two files are byte-identical.

    python python/benchmarks/bench_sweep.py --finger-sweep build/bin/finger_sweep
        [--runs 2000] [--duration 0.25] [--repeat 3]
"""

import argparse
import os
import statistics
import subprocess
import tempfile
import time

import fingersmc


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--finger-sweep", required=True, help="the finger_sweep program")
    parser.add_argument("--runs", type=int, default=2000)
    parser.add_argument("--duration", type=float, default=0.25, help="the run window [s]")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    from dask.distributed import Client, LocalCluster

    sweep = {"runs": args.runs, "seed": 7, "duration": args.duration, "fault_time": "0.1,0.2"}
    cli_s, dask_s = [], []
    with tempfile.TemporaryDirectory() as tmp, LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, host="127.0.0.1", dashboard_address=None
    ) as cluster, Client(cluster) as client:
        client.wait_for_workers(2)
        fingersmc.sweep(client=client, **dict(sweep, runs=20))  # the workers import fingersmc
        out = os.path.join(tmp, "cli.csv")
        for _ in range(args.repeat):
            start = time.perf_counter()
            subprocess.run([args.finger_sweep, "--quiet", "--threads", "2", "--out", out,
                            "--runs", str(args.runs), "--seed", "7", "--duration", str(args.duration),
                            "--fault-time", "0.1,0.2"], check=True)
            cli_s.append(time.perf_counter() - start)
            start = time.perf_counter()
            result = fingersmc.sweep(client=client, **sweep)
            dask_s.append(time.perf_counter() - start)
        with open(out, encoding="utf-8") as f:
            same = f.read() == result.csv_text()
    cli, dask = statistics.median(cli_s), statistics.median(dask_s)
    print(f"{args.runs} runs of {args.duration} s, load average {os.getloadavg()[0]:.1f} at the end")
    print(f"finger_sweep --threads 2: median {cli:.2f} s ({args.runs / cli:.1f} runs/s); all {cli_s}")
    print(f"sweep, 2-worker LocalCluster: median {dask:.2f} s ({args.runs / dask:.1f} runs/s); all {dask_s}")
    print(f"Dask against finger_sweep: {100 * (cli / dask - 1):+.1f} % runs/s; files identical: {same}")


if __name__ == "__main__":
    main()
