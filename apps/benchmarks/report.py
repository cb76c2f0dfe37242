#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Turns Google Benchmark JSON output of the fingersmc suite into the
tables of docs/performance.md and the closed loop's rate plot.

  report.py core.json                    median table of the core
  report.py --peers peers.json           medians and ratios against the peers
  report.py --closed-loop loop.json --plot docs/figures/closed_loop_rate.png

Run it with Debian's /usr/bin/python3 (matplotlib comes from
python3-matplotlib). Medians come from --benchmark_repetitions runs with
--benchmark_report_aggregates_only=true.
"""
import argparse
import json
import sys

# Each peer benchmark and the fingersmc benchmark it is compared with.
PEER_PAIRS = [
    ("BM_pinocchio_aba", "BM_fingersmc_forwardDynamics", "forward dynamics"),
    ("BM_mujoco_mj_forward", "BM_fingersmc_forwardDynamics", "forward dynamics"),
    ("BM_pinocchio_crba", "BM_fingersmc_massMatrix", "M"),
    ("BM_mujoco_crb_fullM", "BM_fingersmc_massMatrix", "M"),
    ("BM_mujoco_mj_fullM", "BM_fingersmc_massMatrix", "M (dense copy only)"),
    ("BM_pinocchio_nonLinearEffects", "BM_fingersmc_coriolisPlusGravity", "C + G"),
    ("BM_pinocchio_rnea", "BM_fingersmc_inverseDynamics", "inverse dynamics"),
    ("BM_mujoco_mj_step_rk4", "BM_fingersmc_rk4Step", "one RK4 step of 1 ms"),
]


def load(path):
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"report.py: {path}: {e}")


def medians(doc, field="cpu_time"):
    """name -> (median value, unit) of every benchmark with a median row."""
    out = {}
    for b in doc.get("benchmarks", []):
        if b.get("aggregate_name") == "median":
            out[b["run_name"]] = (b[field], b.get("time_unit", "ns"), b)
    if not out:  # a run without repetitions: take the plain rows
        for b in doc.get("benchmarks", []):
            if b.get("run_type", "iteration") == "iteration":
                out[b["name"]] = (b[field], b.get("time_unit", "ns"), b)
    return out


def context_lines(doc):
    c = doc.get("context", {})
    keys = ["host_name", "num_cpus", "mhz_per_cpu", "fingersmc_compiler", "fingersmc_cxx_flags",
            "fingersmc_math_errno", "peers", "date"]
    return [f"- {k}: {c[k]}" for k in keys if k in c]


def core_table(doc):
    m = medians(doc)
    print("| benchmark | median CPU time | median wall time |")
    print("|---|---:|---:|")
    for name, (cpu, unit, b) in m.items():
        print(f"| `{name}` | {cpu:.1f} {unit} | {b['real_time']:.1f} {unit} |")


def peer_table(doc):
    m = medians(doc)
    print("| quantity | peer | peer median | fingersmc | fingersmc median | peer / fingersmc |")
    print("|---|---|---:|---|---:|---:|")
    for peer, ours, what in PEER_PAIRS:
        if peer in m and ours in m:
            p, unit, _ = m[peer]
            o, unit_o, _ = m[ours]
            print(f"| {what} | `{peer}` | {p:.1f} {unit} | `{ours}` | {o:.1f} {unit_o} | {p / o:.1f}x |")


def closed_loop_table(doc):
    m = medians(doc, "real_time")
    print("| run | wall ms / simulated s | CPU ms / simulated s | steps / sample | RHS / sample "
          "| error-test failures | max error vs rtol 1e-12 [rad] |")
    print("|---|---:|---:|---:|---:|---:|---:|")

    def cell(b, key, fmt):
        # Not every benchmark has every counter (the plain CVODE loop
        # counts no error-test failures).
        return format(b[key], fmt) if key in b else "-"

    for name, (_, _, b) in m.items():
        cells = [cell(b, "ms_per_sim_s", ".1f"), cell(b, "cpu_ms_per_sim_s", ".1f"),
                 cell(b, "steps_per_sample", ".1f"), cell(b, "rhs_per_sample", ".1f"),
                 cell(b, "err_test_fails", ".0f"), cell(b, "max_err_rad", ".2e")]
        print(f"| `{name.replace('/real_time', '')}` | " + " | ".join(cells) + " |")


def plot_rate(doc, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    m = medians(doc, "real_time")
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for integrator, style in (("cvode", "o-"), ("erk", "s-")):
        pts = sorted((b["rate_Hz"], b["cpu_ms_per_sim_s"]) for n, (_, _, b) in m.items()
                     if n.startswith(f"BM_closedLoopRate/{integrator}/"))
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, label=f"{integrator}, rtol 1e-8")
    ax.axvspan(200, 602, color="0.9", label="sampled loop unstable (dt > 1.66 ms)")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("sampling rate [Hz]")
    ax.set_ylabel("CPU time per simulated second [ms]")
    ax.set_title("Closed loop, paper scenario (spec 7)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(png, dpi=120)
    print(f"report.py: wrote {png}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("core", nargs="?", help="JSON of fingersmc_bench_core")
    ap.add_argument("--peers", help="JSON of fingersmc_bench_peers")
    ap.add_argument("--closed-loop", help="JSON of fingersmc_bench_closed_loop")
    ap.add_argument("--plot", help="PNG to write the rate sweep to (needs --closed-loop)")
    a = ap.parse_args()
    if not (a.core or a.peers or a.closed_loop):
        ap.error("give at least one JSON file")
    for path, table in ((a.core, core_table), (a.peers, peer_table), (a.closed_loop, closed_loop_table)):
        if path:
            doc = load(path)
            print(f"\n{path}:\n")
            print("\n".join(context_lines(doc)) + "\n")
            table(doc)
    if a.plot:
        if not a.closed_loop:
            ap.error("--plot needs --closed-loop")
        plot_rate(load(a.closed_loop), a.plot)


if __name__ == "__main__":
    main()
