#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-3-Clause
"""The paper's Fig. 8 from Python: the tracking errors e = theta_ref - theta
of the three joints against time in the paper scenario, with the PIP
friction fault (its switch-on time marked), computed by
fingersmc.run_scenario and drawn with matplotlib.

    python docs/examples/fig8.py [--out fig8_tracking_errors.png] [KEY=VALUE ...]

KEY=VALUE are run_scenario's keywords (finger_sim's options), e.g.
fault_mu=2e-3 or controller=pid. Needs the fingersmc package and matplotlib
(pip install matplotlib) in the interpreter that runs it.
"""

import argparse
import math

import fingersmc

JOINTS = ("MCP", "PIP", "DIP")
RAD_TO_DEG = 180.0 / math.pi


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", default="fig8_tracking_errors.png", help="the PNG to write")
    parser.add_argument("options", nargs="*", metavar="KEY=VALUE", help="run_scenario keywords")
    args = parser.parse_args()
    options = dict(o.split("=", 1) for o in args.options)

    import matplotlib

    matplotlib.use("Agg")  # files only, no display
    import matplotlib.pyplot as plt

    trace = fingersmc.run_scenario(**options)
    t = trace["t"]
    fig, axes = plt.subplots(3, 1, figsize=(7, 6.5), sharex=True)
    for j, ax in enumerate(axes):
        error_deg = (trace[f"theta_ref_{j + 1}"] - trace[f"theta_{j + 1}"]) * RAD_TO_DEG
        ax.plot(t, error_deg, linewidth=1.0)
        ax.set_ylabel(f"{JOINTS[j]} error [deg]")
        ax.grid(True, alpha=0.3)
        if math.isfinite(trace.fault_from_s):
            ax.axvline(trace.fault_from_s, color="tab:red", linestyle=":", linewidth=1.0, label="fault on")
    axes[0].set_title("Tracking errors with the PIP fault (paper Fig. 8)")
    if math.isfinite(trace.fault_from_s):
        axes[0].legend(loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    worst = ", ".join(f"{n} {e:.3f}" for n, e in zip(JOINTS, trace.max_error_deg))
    print(f"wrote {args.out}: max tracking error [deg] {worst}")


if __name__ == "__main__":
    main()
