#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Plots finger_sweep summaries: the distribution of the max tracking error
per joint, one histogram per controller, against the paper's bounds; and
prints a Markdown table of the fraction of runs within the bounds.

    scripts/plot_sweep.py sweep_smc.csv [sweep_ctc.csv ...] --out docs/figures/robustness_max_error.png

Each CSV is one finger_sweep output (its controller column names it).
Needs Debian's matplotlib and numpy (scripts/install-deps.sh), hence
/usr/bin/python3.
"""

import argparse
import csv
import math
import os
import sys

JOINTS = ("MCP", "PIP", "DIP")


def load(path):
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise SystemExit("plot_sweep.py: %s: no rows" % path)
    need = ["controller", "status", "within_bounds"] + ["max_error_deg_%d" % j for j in (1, 2, 3)]
    missing = [c for c in need if c not in rows[0]]
    if missing:
        raise SystemExit("plot_sweep.py: %s:1: missing column(s) %s (not a finger_sweep file?)"
                         % (path, ", ".join(missing)))
    return rows


def percentile(sorted_values, p):
    if not sorted_values:
        return float("nan")
    return sorted_values[min(len(sorted_values) - 1, int(round(p * (len(sorted_values) - 1))))]


def summarize(rows):
    ok = [r for r in rows if r["status"] == "ok"]
    s = {"controller": rows[0]["controller"], "runs": len(rows), "failed": len(rows) - len(ok),
         "within": sum(int(r["within_bounds"]) for r in rows)}
    for j in (1, 2, 3):
        v = sorted(float(r["max_error_deg_%d" % j]) for r in ok)
        s["median_%d" % j] = percentile(v, 0.5)
        s["p95_%d" % j] = percentile(v, 0.95)
        s["worst_%d" % j] = v[-1] if v else float("nan")
    return s


def table(summaries, bounds):
    out = ["| controller | runs | within bounds | failed | max error MCP / PIP / DIP [deg]: median | 95th percentile | worst |",
           "|---|---|---|---|---|---|---|"]
    for s in summaries:
        def three(key):
            return " / ".join("%.3g" % s["%s_%d" % (key, j)] for j in (1, 2, 3))
        out.append("| %s | %d | %d (%.1f %%) | %d | %s | %s | %s |" % (
            s["controller"], s["runs"], s["within"], 100.0 * s["within"] / s["runs"], s["failed"],
            three("median"), three("p95"), three("worst")))
    out.append("")
    out.append("Bounds (paper, section 4): MCP %g, PIP %g, DIP %g deg, max |error| over the whole run." % bounds)
    return "\n".join(out)


def plot(datasets, bounds, out, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    import numpy as np

    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    for j, ax in enumerate(axes):
        col = "max_error_deg_%d" % (j + 1)
        values = [np.array([float(r[col]) for r in rows if r["status"] == "ok"]) for rows in datasets]
        finite = np.concatenate([v[np.isfinite(v)] for v in values if v.size]) if values else np.array([])
        lo = max(min(finite.min(), bounds[j]) * 0.8, 1e-4) if finite.size else 1e-3
        hi = max(finite.max(), bounds[j]) * 1.25 if finite.size else 1.0
        bins = np.logspace(math.log10(lo), math.log10(hi), 60)
        for rows, v in zip(datasets, values):
            within = 100.0 * sum(int(r["within_bounds"]) for r in rows) / len(rows)
            ax.hist(np.clip(v, lo, hi), bins=bins, histtype="step", linewidth=1.6,
                    label="%s (%.0f %% within)" % (rows[0]["controller"], within))
        ax.axvline(bounds[j], color="k", linestyle="--", linewidth=1.2)
        ax.text(bounds[j], ax.get_ylim()[1] * 0.95, " paper bound %g deg" % bounds[j], va="top", fontsize=8)
        ax.set_xscale("log")
        # Plain numbers at 1-2-5 steps (decades only over a wide range).
        steps = (1, 2, 5) if hi / lo < 300 else (1,)
        ticks = [m * 10.0 ** e for e in range(-5, 7) for m in steps if lo <= m * 10.0 ** e <= hi]
        ax.xaxis.set_major_locator(matplotlib.ticker.FixedLocator(ticks))
        ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda x, _p: "%g" % x))
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("max |tracking error| over the run [deg]")
        ax.set_title(JOINTS[j])
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("runs")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=max(1, len(labels)), fontsize=9, frameon=False)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    fig.savefig(out, dpi=110)
    print("plot_sweep.py: wrote %s" % out, file=sys.stderr)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("csv", nargs="+", help="finger_sweep output files, one per controller")
    ap.add_argument("--out", help="PNG to write (default: no plot, only the table)")
    ap.add_argument("--bounds", default="0.1,0.8,0.8", help="MCP,PIP,DIP bounds in deg (default: the paper's)")
    ap.add_argument("--title", default="finger_sweep: distribution of the max tracking error per run")
    a = ap.parse_args()
    try:
        bounds = tuple(float(x) for x in a.bounds.split(","))
    except ValueError:
        raise SystemExit("plot_sweep.py: --bounds: expected three numbers (got %r)" % a.bounds)
    if len(bounds) != 3:
        raise SystemExit("plot_sweep.py: --bounds: expected three numbers (got %r)" % a.bounds)
    datasets = []
    for path in a.csv:
        try:
            datasets.append(load(path))
        except OSError as e:
            raise SystemExit("plot_sweep.py: %s: %s" % (path, e.strerror))
    print(table([summarize(d) for d in datasets], bounds))
    if a.out:
        plot(datasets, bounds, a.out, a.title)
    return 0


if __name__ == "__main__":
    sys.exit(main())
