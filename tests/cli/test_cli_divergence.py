#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs that leave physics stop: --max-angle, --max-faults, --keep-partial
(finger_sim), and the diverged rows of finger_sweep."""

import math
import os
import re
import sys

import cli_support as S
from cli_support import check, fresh_dir, read_trace, run

TWO_PI = 2.0 * math.pi


def one_line(err):
    return err.strip() if err.count("\n") == 1 and err.endswith("\n") else None


def group_divergence(_args):
    angle_limit()
    fault_limit()
    partial_trace()
    sweep_rows()


def angle_limit():
    """--filter-tau 0 spins the MCP joint: the run stops at the first sample
    beyond 2 pi, with one line naming sample, time, joint and angle, exit 1,
    and no trace file; a tighter --max-angle stops it at the first sample of
    the default run beyond that bound."""
    d = fresh_dir("div_angle")
    rc, _, err = run(["--filter-tau", "0", "--out", "t.csv"], cwd=d)
    line = one_line(err)
    m = re.search(r"diverged at sample (\d+) \(t = ([0-9.]+) s\): MCP angle ([-0-9.e]+) rad .* limit of "
                  r"6\.283185307179586 rad$", line or "")
    check(rc == 1 and m is not None, f"--filter-tau 0: exit 1 with one line naming the divergence (rc {rc}: {err!r})")
    check(os.listdir(d) == [], f"--filter-tau 0: no trace left behind ({os.listdir(d)})")
    if m:
        check(abs(float(m.group(3))) > TWO_PI and abs(float(m.group(2)) - int(m.group(1)) * 1e-3) < 1e-9,
              f"--filter-tau 0: the angle named is beyond 2 pi at t = k dt ({line})")

    base = S.trace_of([], "div_base")
    if base is None:
        return
    c = base[2]
    worst = [max(abs(c[f"theta_{j}"][k]) for j in (1, 2, 3)) for k in range(len(c["t"]))]
    bound = 0.5 * max(worst)
    first = next(k for k, v in enumerate(worst) if v > bound)
    rc, _, err = run(["--max-angle", repr(bound), "--out", "t.csv", "--keep-partial"], cwd=d)
    check(rc == 1 and f"diverged at sample {first} " in err,
          f"--max-angle {bound:.4g}: stops at sample {first}, the first beyond it (rc {rc}: {err.strip()})")
    if check(os.path.exists(os.path.join(d, "t.csv")), "--max-angle --keep-partial: the trace is written"):
        rows = read_trace(os.path.join(d, "t.csv"))[1]
        check(len(rows) == first + 1 and rows == base[1][: first + 1],
              f"--max-angle --keep-partial: the trace is the default run's first {first + 1} rows (got {len(rows)})")
    for bad, msg in ((["--max-angle", "0"], "--max-angle: must be positive"),
                     (["--max-angle", "inf"], "--max-angle: must be a finite number"),
                     (["--max-faults", "-1"], "--max-faults: must be between 0 and"),
                     (["--max-faults", "1.5"], "--max-faults:")):
        rc, _, err = run(bad + ["--out", "bad.csv"], cwd=d)
        check(rc == 2 and one_line(err) is not None and msg in err, f"{' '.join(bad)}: exit 2, one line {msg!r} ({err!r})")


def fault_limit():
    """Without the angle bound, the spinning run's controller rejects its
    measurements: it stops after --max-faults of them in a row; 0 lets it
    run to the end (the old behaviour)."""
    d = fresh_dir("div_faults")
    rc, _, err = run(["--filter-tau", "0", "--max-angle", "none", "--out", "t.csv"], cwd=d)
    m = re.search(r"diverged at sample (\d+) .*: the controller rejected 100 measurements in a row", err)
    check(rc == 1 and m is not None, f"--max-angle none: stops on 100 rejected measurements (rc {rc}: {err.strip()})")
    rc5, _, err5 = run(["--filter-tau", "0", "--max-angle", "none", "--max-faults", "5", "--out", "t.csv"], cwd=d)
    m5 = re.search(r"diverged at sample (\d+) .*: the controller rejected 5 measurements in a row", err5)
    check(rc5 == 1 and m5 is not None and m is not None and int(m5.group(1)) == int(m.group(1)) - 95,
          f"--max-faults 5: stops 95 samples earlier than 100 ({err5.strip()})")
    rc0, _, err0 = run(["--filter-tau", "0", "--max-angle", "none", "--max-faults", "0", "--out", "t.csv",
                        "--quiet"], cwd=d)
    check(rc0 == 0 and len(read_trace(os.path.join(d, "t.csv"))[1]) == 961,
          f"--max-angle none --max-faults 0: no bound, the whole run (rc {rc0}: {err0.strip()})")


def partial_trace():
    """--keep-partial keeps the rows up to the stop (the stopping row last);
    without it an earlier file at --out is kept untouched."""
    d = fresh_dir("div_partial")
    with open(os.path.join(d, "t.csv"), "w") as f:
        f.write("earlier\n")
    rc, _, _ = run(["--filter-tau", "0", "--out", "t.csv"], cwd=d)
    with open(os.path.join(d, "t.csv")) as f:
        check(rc == 1 and f.read() == "earlier\n", "a diverged run keeps the earlier file at --out")
    rc, _, err = run(["--filter-tau", "0", "--out", "t.csv", "--keep-partial"], cwd=d)
    with open(os.path.join(d, "t.csv")) as f:
        if not check(f.read() != "earlier\n", "--keep-partial: the partial trace replaces the earlier file"):
            return
    header, rows, cols, _ = read_trace(os.path.join(d, "t.csv"))
    m = re.search(r"diverged at sample (\d+)", err)
    check(rc == 1 and m is not None and len(rows) == int(m.group(1)) + 1 and abs(cols["theta_1"][-1]) > TWO_PI
          and all(abs(v) <= TWO_PI for v in cols["theta_1"][:-1]),
          f"--keep-partial: rows 0..k of the stop, the last beyond 2 pi (rc {rc}, {len(rows)} rows)")
    check(sorted(os.listdir(d)) == ["t.csv"], f"--keep-partial: no temporary file left ({os.listdir(d)})")


def sweep_rows():
    """finger_sweep records a diverged run in its status column and goes on."""
    if not S.SWEEP:
        return
    d = fresh_dir("div_sweep")
    args = ["--runs", "4", "--threads", "1", "--duration", "0.3", "--quiet", "--out"]
    rc, _, err = S.run_exe(S.SWEEP, args + ["ok.csv"], cwd=d, timeout=120)
    rc2, _, err2 = S.run_exe(S.SWEEP, args + ["div.csv", "--max-angle", "0.05"], cwd=d, timeout=120)
    status = []
    for name in ("ok.csv", "div.csv"):
        path = os.path.join(d, name)
        if os.path.exists(path):
            header, rows, cols, _ = read_trace_text(path)
            status.append(cols["status"])
    check(rc == 0 and rc2 == 0 and status == [["ok"] * 4, ["diverged"] * 4],
          f"finger_sweep --max-angle 0.05: every row says diverged, the sweep ends with 0 ({status}; {err2.strip()})")


def read_trace_text(path):
    with open(path, encoding="ascii") as f:
        lines = f.read().splitlines()
    header = lines[0].split(",")
    rows = [ln.split(",") for ln in lines[1:]]
    return header, rows, {h: [r[i] for r in rows] for i, h in enumerate(header)}, lines


if __name__ == "__main__":
    sys.exit(S.main({"divergence": group_divergence}))
