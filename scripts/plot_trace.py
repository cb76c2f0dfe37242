#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Turn a finger_sim trace into PNG figures like the paper's.

    /usr/bin/python3 scripts/plot_trace.py TRACE [--data CSV] [--outdir DIR]

Writes into DIR (default: the trace's folder; created when missing):
  fig6_reference_fit.png    the fitted reference against the data points (paper Fig. 6)
  fig7_fault_torque.png     the PIP fault torque tau_fault_2 (paper Fig. 7)
  fig8_joint_angles.png     reference and actual joint angles, tracking errors (paper Fig. 8)
  fig9_fingertip_path.png   fingertip path, reference against actual (paper Fig. 9)
  fig10_tendon_forces.png   flexor and extensor tendon forces (paper Fig. 10)

The reference fingertip is computed from theta_ref and the link lengths
(spec 1; Table 1 lengths unless --lengths is given). Uses Debian's
python3-matplotlib and python3-numpy: run it with /usr/bin/python3.
Bad input: one line on stderr and exit status 2.
"""

import argparse
import csv
import math
import os
import sys

TRACE_COLUMNS = (
    "t,theta_ref_1,theta_ref_2,theta_ref_3,theta_1,theta_2,theta_3,omega_1,omega_2,omega_3,"
    "sigma_1,sigma_2,sigma_3,u_1,u_2,u_3,u_eq_hat_1,u_eq_hat_2,u_eq_hat_3,F_flex_1,F_flex_2,"
    "F_flex_3,F_ext_1,F_ext_2,F_ext_3,tip_x,tip_y,tau_fault_2"
).split(",")
DATA_COLUMNS = ("t_s", "mcp_deg", "pip_deg", "dip_deg")
JOINTS = ("MCP", "PIP", "DIP")
DEFAULT_LENGTHS_M = (0.038, 0.021, 0.016)  # spec 2, Table 1
RAD_TO_DEG = 180.0 / math.pi
COLORS = ("tab:blue", "tab:orange", "tab:green")


class InputError(Exception):
    """Bad input: the message is the whole line to print."""


def read_csv(path, required, what):
    """Columns of a CSV file with a header row, as lists of floats."""
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:
            lines = [ln for ln in f if ln.strip() and not ln.lstrip().startswith("#")]
    except OSError as e:
        raise InputError(f"{path}: cannot read the {what}: {e.strerror}")
    except UnicodeDecodeError:
        raise InputError(f"{path}: the {what} is not text (UTF-8)")
    rows = list(csv.reader(lines))
    if not rows:
        raise InputError(f"{path}: the {what} is empty (no header row)")
    header = [h.strip() for h in rows[0]]
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(f"{path}:1: the {what} lacks column '{missing[0]}'")
    if len(rows) < 2:
        raise InputError(f"{path}: the {what} has a header but no data rows")
    index = {name: header.index(name) for name in required}
    columns = {name: [] for name in required}
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(f"{path}:{n}: expected {len(header)} fields, got {len(row)}")
        for name, i in index.items():
            try:
                columns[name].append(float(row[i]))
            except ValueError:
                raise InputError(f"{path}:{n}: field '{name}': not a number: {row[i]!r}")
    return columns


def forward_tip(th1, th2, th3, lengths):
    """Fingertip of spec 1: L1 (c1, s1) + L2 (c12, s12) + L3 (c123, s123)."""
    l1, l2, l3 = lengths
    a12 = th1 + th2
    a123 = a12 + th3
    x = l1 * math.cos(th1) + l2 * math.cos(a12) + l3 * math.cos(a123)
    y = l1 * math.sin(th1) + l2 * math.sin(a12) + l3 * math.sin(a123)
    return x, y


def finger_points(th, lengths):
    """Joint positions of the finger at angles th (for posture sketches)."""
    pts = [(0.0, 0.0)]
    angle = 0.0
    x = y = 0.0
    for theta, length in zip(th, lengths):
        angle += theta
        x += length * math.cos(angle)
        y += length * math.sin(angle)
        pts.append((x, y))
    return pts


def fault_onset(t, tau):
    """Time of the first nonzero fault torque, or None."""
    for ti, v in zip(t, tau):
        if v != 0.0:
            return ti
    return None


def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("trace", help="finger_sim trace CSV")
    p.add_argument("--data", default=None,
                   help="reference data CSV (t_s,mcp_deg,pip_deg,dip_deg) for Fig. 6; default: "
                        "the repository's data/index_finger_closing.csv when it exists; 'none' to omit")
    p.add_argument("--outdir", default=None, help="folder for the PNGs, created when missing (default: the trace's folder)")
    p.add_argument("--lengths", default=None,
                   help="link lengths L1,L2,L3 [m] for the reference fingertip (default: Table 1)")
    p.add_argument("--dpi", type=int, default=120, help="resolution of the PNGs (default 120)")
    return p.parse_args(argv)


def parse_lengths(text):
    """The --lengths value: Table 1's lengths when not given."""
    lengths = DEFAULT_LENGTHS_M
    if text is not None:
        try:
            lengths = tuple(float(v) for v in text.split(","))
        except ValueError:
            raise InputError(f"--lengths: expected three numbers (got {text!r})")
        if len(lengths) != 3 or not all(v > 0 and math.isfinite(v) for v in lengths):
            raise InputError(f"--lengths: expected three positive numbers (got {text!r})")
    return lengths


def read_reference_data(data_arg):
    """The reference data for Fig. 6, or None when there is none to plot."""
    here = os.path.dirname(os.path.abspath(__file__))
    default_data = os.path.normpath(os.path.join(here, "..", "data", "index_finger_closing.csv"))
    data_path = data_arg
    if data_path is None and os.path.isfile(default_data):
        data_path = default_data
    data = None
    if data_path is not None and data_path != "none":
        data = read_csv(data_path, DATA_COLUMNS, "reference data")
    return data


def make_outdir(args):
    """The output folder, created when missing."""
    outdir = args.outdir if args.outdir is not None else (os.path.dirname(args.trace) or ".")
    if os.path.exists(outdir) and not os.path.isdir(outdir):
        raise InputError(f"--outdir: '{outdir}' exists and is not a folder")
    try:
        os.makedirs(outdir, exist_ok=True)
    except OSError as e:
        raise InputError(f"--outdir: cannot create folder '{outdir}': {e.strerror}")
    return outdir


def read_inputs(args):
    """Every input checked: (lengths, trace, data, outdir); InputError on bad input."""
    lengths = parse_lengths(args.lengths)
    tr = read_csv(args.trace, TRACE_COLUMNS, "trace")
    data = read_reference_data(args.data)
    # Created only once every input has been read, so that bad input
    # leaves nothing behind.
    outdir = make_outdir(args)
    return lengths, tr, data, outdir


class FigureWriter:
    """Saves each figure as a PNG in the output folder and keeps its path,
    so that main can list what was written."""

    def __init__(self, plt, outdir, dpi):
        self.plt = plt
        self.outdir = outdir
        self.dpi = dpi
        self.written = []

    def save(self, fig, name):
        path = os.path.join(self.outdir, name)
        fig.tight_layout()
        fig.savefig(path, dpi=self.dpi)
        self.plt.close(fig)
        self.written.append(path)


def mark_onset(ax, onset):
    """A dotted line at the fault onset, when the run has a fault."""
    if onset is not None:
        ax.axvline(onset, color="gray", linestyle=":", linewidth=1)


# Fig. 6: the sixth-order fit (the trace's theta_ref) against the data.
def plot_reference_fit(plt, out, tr, data):
    t = tr["t"]
    fig, ax = plt.subplots(figsize=(7, 4.2))
    for j in range(3):
        ax.plot(t, [v * RAD_TO_DEG for v in tr[f"theta_ref_{j + 1}"]], color=COLORS[j],
                label=f"{JOINTS[j]} fit")
        if data is not None:
            ax.plot(data["t_s"], data[DATA_COLUMNS[j + 1]], "o", color=COLORS[j], markersize=5,
                    markerfacecolor="none", label=f"{JOINTS[j]} data")
    ax.set_xlabel("time [s]")
    ax.set_ylabel("joint angle [deg]")
    ax.set_title("Reference: polynomial fit to the sampled joint angles (paper Fig. 6)")
    ax.grid(True, alpha=0.3)
    ax.legend(ncol=3, fontsize=8)
    out.save(fig, "fig6_reference_fit.png")


# Fig. 7: the PIP friction fault torque.
def plot_fault_torque(plt, out, tr, onset):
    t = tr["t"]
    fig, ax = plt.subplots(figsize=(7, 3.2))
    ax.plot(t, [v * 1e3 for v in tr["tau_fault_2"]], color="tab:red")
    mark_onset(ax, onset)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("tau_fault,2 [mN m]")
    ax.set_title("PIP Coulomb friction fault torque (paper Fig. 7, eq. 17)"
                 + ("" if onset is not None else ": no fault in this run"))
    ax.grid(True, alpha=0.3)
    out.save(fig, "fig7_fault_torque.png")


# Fig. 8: reference and actual angles, and the tracking errors.
def plot_joint_angles(plt, out, tr, onset):
    t = tr["t"]
    fig, axes = plt.subplots(3, 2, figsize=(10, 7.5), sharex=True)
    for j in range(3):
        ref = [v * RAD_TO_DEG for v in tr[f"theta_ref_{j + 1}"]]
        act = [v * RAD_TO_DEG for v in tr[f"theta_{j + 1}"]]
        err = [r - a for r, a in zip(ref, act)]
        ax = axes[j][0]
        ax.plot(t, ref, color="black", linestyle="--", linewidth=1.2, label="reference")
        ax.plot(t, act, color=COLORS[j], linewidth=1.0, label="actual")
        ax.set_ylabel(f"{JOINTS[j]} [deg]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8, loc="upper left")
        ax = axes[j][1]
        ax.plot(t, err, color=COLORS[j], linewidth=1.0)
        mark_onset(ax, onset)
        ax.set_ylabel(f"{JOINTS[j]} error [deg]")
        ax.grid(True, alpha=0.3)
        peak = max(abs(e) for e in err)
        ax.set_title(f"max |error| {peak:.3f} deg", fontsize=9)
    axes[0][0].set_title("Joint angles (paper Fig. 8)")
    axes[2][0].set_xlabel("time [s]")
    axes[2][1].set_xlabel("time [s]")
    out.save(fig, "fig8_joint_angles.png")


# The finger sketched at the first and the last sample, under the paths.
def draw_finger_postures(ax, tr, lengths):
    for k in (0, len(tr["t"]) - 1):
        th = (tr["theta_1"][k], tr["theta_2"][k], tr["theta_3"][k])
        pts = finger_points(th, lengths)
        ax.plot([p[0] * 1e3 for p in pts], [p[1] * 1e3 for p in pts], "-", color="lightgray",
                linewidth=5, solid_capstyle="round", zorder=0)
        ax.plot([p[0] * 1e3 for p in pts], [p[1] * 1e3 for p in pts], "o", color="gray",
                markersize=3, zorder=1)


# Fig. 9: fingertip path, the reference from theta_ref (spec 1).
def plot_fingertip_path(plt, out, tr, lengths, onset):
    t = tr["t"]
    ref_tip = [forward_tip(a, b, c, lengths)
               for a, b, c in zip(tr["theta_ref_1"], tr["theta_ref_2"], tr["theta_ref_3"])]
    fig, (ax, axd) = plt.subplots(1, 2, figsize=(11, 5.2), gridspec_kw={"width_ratios": [1.2, 1]})
    draw_finger_postures(ax, tr, lengths)
    ax.plot([p[0] * 1e3 for p in ref_tip], [p[1] * 1e3 for p in ref_tip], "--", color="black",
            linewidth=1.5, label="reference")
    ax.plot([v * 1e3 for v in tr["tip_x"]], [v * 1e3 for v in tr["tip_y"]], color="tab:red",
            linewidth=1.0, label="actual")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [mm] (along the metacarpal)")
    ax.set_ylabel("y [mm] (palm side)")
    ax.set_title("Fingertip path (paper Fig. 9)\ngrey: the finger at start and end", fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=9)
    # The paths overlap at this scale: the distance between them shows the error.
    dev = [math.hypot(x - rx, y - ry) * 1e6
           for (rx, ry), x, y in zip(ref_tip, tr["tip_x"], tr["tip_y"])]
    axd.plot(t, dev, color="tab:red", linewidth=1.0)
    mark_onset(axd, onset)
    axd.set_xlabel("time [s]")
    axd.set_ylabel("|tip - reference tip| [um]")
    axd.set_title(f"Fingertip deviation, max {max(dev):.0f} um", fontsize=10)
    axd.grid(True, alpha=0.3)
    out.save(fig, "fig9_fingertip_path.png")


# Fig. 10: tendon forces.
def plot_tendon_forces(plt, out, tr, onset):
    t = tr["t"]
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    for j in range(3):
        ax1.plot(t, tr[f"F_flex_{j + 1}"], color=COLORS[j], label=f"F_{j + 1} (link {j + 1})")
        ax2.plot(t, tr[f"F_ext_{j + 1}"], color=COLORS[j], label=f"F'_{j + 1} (link {j + 1})")
    ax1.set_ylabel("flexor force [N]")
    ax2.set_ylabel("extensor force [N]")
    ax2.set_xlabel("time [s]")
    ax1.set_title("Tendon forces, pull-only allocation (paper Fig. 10, spec 4)")
    for ax in (ax1, ax2):
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        mark_onset(ax, onset)
    out.save(fig, "fig10_tendon_forces.png")


def main(argv):
    args = parse_args(argv)
    try:
        lengths, tr, data, outdir = read_inputs(args)
    except InputError as e:
        print(f"plot_trace.py: {e}", file=sys.stderr)
        return 2

    # Imported only once the inputs are checked, so that bad input is
    # refused before matplotlib is loaded.
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = FigureWriter(plt, outdir, args.dpi)
    plot_reference_fit(plt, out, tr, data)
    onset = fault_onset(tr["t"], tr["tau_fault_2"])
    plot_fault_torque(plt, out, tr, onset)
    plot_joint_angles(plt, out, tr, onset)
    plot_fingertip_path(plt, out, tr, lengths, onset)
    plot_tendon_forces(plt, out, tr, onset)

    for path in out.written:
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
