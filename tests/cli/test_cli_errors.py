#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Bad input and failures of finger_sim: exit codes, one line naming the
flag, nothing partial left, an earlier trace kept, SIGINT cleaned up."""

import os
import signal
import stat
import subprocess
import sys
import time

import cli_support as S
from cli_support import check, fresh_dir, run


def group_errors():
    d = fresh_dir("errors")
    # An earlier trace that a failed run must not touch.
    keep = os.path.join(d, "finger_sim.csv")
    with open(keep, "w") as f:
        f.write("earlier result\n")
    os.makedirs(os.path.join(d, "adir"))
    with open(os.path.join(d, "empty.csv"), "w"):
        pass
    with open(os.path.join(d, "header_only.csv"), "w") as f:
        f.write("t_s,mcp_deg,pip_deg,dip_deg\n")
    with open(os.path.join(d, "garbage.csv"), "wb") as f:
        f.write(bytes(range(256)) * 8)
    with open(os.path.join(d, "backwards.csv"), "w") as f:
        f.write("t_s,mcp_deg,pip_deg,dip_deg\n" + "".join(f"{0.9 - 0.08 * k},1,2,3\n" for k in range(10)))
    before = sorted(os.listdir(d))
    for args, want in bad_arguments():
        S.check_refused(args, want, d, before, keep)
    failed_and_interrupted_runs(d, before, keep)


def bad_arguments():
    """(arguments, text the one line must contain) of each bad command line."""
    return [
        (["--dt", "-1"], "--dt: must be positive (got -1)"),
        (["--dt", "0"], "--dt: must be positive"),
        (["--dt", "nan"], "--dt: must be a finite number"),
        (["--dt", "inf"], "--dt: must be a finite number"),
        (["--dt", "1ms"], "--dt: expected a number"),
        (["--dt"], "--dt: missing value"),
        (["--dt", "0.001", "--dt", "0.002"], "--dt: given more than once"),
        (["--dt", "1e-10"], "--dt:"),  # absurd size: refused with the estimate
        (["--dt", "5"], "--dt: 5 s is longer than the duration"),
        (["--duration", "-0.5"], "--duration: must be positive"),
        (["--duration", "1e9"], "samples"),
        (["--lambda", "1,2"], "--lambda: expected 1 or 3"),
        (["--lambda", "50,-1,50"], "--lambda: value 2 must be positive"),
        (["--gamma", "x"], "--gamma: expected a number"),
        (["--filter-tau", "-1"], "--filter-tau: must not be negative"),
        (["--fault-mu", "-1e-3"], "--fault-mu: must not be negative"),
        (["--fault-time", "nan"], "--fault-time: must be a finite number"),
        (["--no-fault", "--no-fault"], "--no-fault: given more than once"),
        (["--no-fault", "--fault-mu", "1e-3"], "--no-fault: conflicts with --fault-mu"),
        (["--friction", "coulomb"], "--friction: expected one of exact, tanh"),
        (["--init-ueq", "cold"], "--init-ueq: expected one of gravity, zero"),
        (["--model-scale", "0"], "--model-scale: must be positive"),
        (["--gravity", "1,2,3"], "--gravity: expected 2"),
        (["--controller", "lqr"], "--controller: expected one of smc, smc-model, ctc, pid"),
        (["--integrator", "rk4"], "--integrator: expected one of cvode, erk"),
        (["--rtol", "0"], "--rtol: must be positive"),
        (["--rtol", "1e-300"], "--rtol:"),
        (["--atol", "-1"], "--atol: must be positive"),
        (["--fit-order", "11"], "--fit-order: must be between 0 and 10"),
        (["--fit-order", "two"], "--fit-order: expected a whole number"),
        (["--erk-steps", "8"], "--erk-steps: does not apply to --integrator cvode (only to erk)"),
        (["--integrator", "erk", "--erk-steps", "-1"], "--erk-steps: must be between 0 and 100000"),
        (["--integrator", "erk", "--erk-steps", "2.5"], "--erk-steps: expected a whole number"),
        (["--bogus"], "not expected: --bogus"),
        (["stray"], "not expected: stray"),
        (["--reference", "missing.csv"], "missing.csv"),
        (["--reference", "adir"], "adir"),
        (["--reference", "empty.csv"], "empty.csv"),
        (["--reference", "header_only.csv"], "header_only.csv"),
        (["--reference", "garbage.csv"], "garbage.csv"),
        (["--reference", "backwards.csv"], "backwards.csv:3"),
        (["--fit-order", "10", "--reference", "header_only.csv"], "header_only.csv"),
        (["--out", "adir"], "--out: 'adir' is a directory"),
        (["--out", "nofolder/x.csv"], "--out: folder 'nofolder' does not exist"),
        (["--out", ""], "--out: expected a file name"),
        (["--out", "/dev/null"], "--out: '/dev/null' exists and is not a regular file"),
        (["--config", "missing.toml"], "--config: cannot read 'missing.toml'"),
        (["--config", "adir"], "--config: 'adir' is a directory"),
        (["--config", "a.toml", "--config", "b.toml"], "--config: given more than once"),
        (["--reference", ""], "--reference: expected a file name"),
        (["--dt=", "--out", "x.csv"], "--dt: missing value after '='"),
        (["--no-fault=false"], "--no-fault: takes no value"),
        (["--controller", "pid", "--gamma", "100"], "--gamma: does not apply to --controller pid"),
        (["--controller", "ctc", "--filter-tau", "0.002"], "--filter-tau: does not apply to --controller ctc"),
        (["--controller", "smc-model", "--init-ueq", "zero"], "--init-ueq: does not apply to --controller smc-model"),
        (["--ctc-kp", "1000"], "--ctc-kp: does not apply to --controller smc (only to ctc)"),
        (["--controller", "pid", "--boundary-layer", "1"], "--boundary-layer: does not apply to --controller pid"),
        (["--controller", "ctc", "--pid-no-gravity-ff"], "--pid-no-gravity-ff: does not apply to --controller ctc"),
        (["--controller", "smc-model", "--boundary-layer", "0"], "--boundary-layer: value 1 must be positive"),
        (["--controller", "ctc", "--ctc-kd", "1,2"], "--ctc-kd: expected 1 or 3"),
        (["--controller", "pid", "--pid-ki", "1,-1,2"], "--pid-ki: value 2 must not be negative"),
        (["--controller", "pid", "--pid-integral-limit", "nan"], "--pid-integral-limit: must be a finite number"),
    ]


def failed_and_interrupted_runs(d, before, keep):
    """A failed simulation, an interrupted run and a successful one, in the
    folder d (its files: before) with an earlier trace keep."""
    # Simulation failure: exit 1, one line, nothing partial, nothing destroyed.
    # (Gamma 1e6 makes the sampled loop explode; CVODE stops with CV_TOO_MUCH_WORK.)
    rc, out, err = run(["--gamma", "1e6"], cwd=d)
    check(rc == 1 and err.startswith("finger_sim: simulation failed:") and err.count("\n") == 1,
          f"--gamma 1e6: exit 1 with one line (rc {rc}: {err!r})")
    check(sorted(os.listdir(d)) == before, "failed simulation: no temporary or partial file left")
    check(open(keep).read() == "earlier result\n", "failed simulation: the earlier trace is untouched")
    # Interrupted run: while it runs, the rows go to a hidden temporary file
    # next to the target; SIGINT removes it and keeps the earlier trace.
    # Long enough that the fast integrator cannot finish before the signal.
    p = subprocess.Popen([S.EXE, "--duration", "600", "--integrator", "erk", "--quiet"], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    temp_seen = []
    for _ in range(100):  # up to 5 s for the temporary file to appear
        temp_seen = [n for n in os.listdir(d) if n.startswith(".finger_sim.csv.") and n.endswith(".tmp")]
        if temp_seen or p.poll() is not None:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    check(len(temp_seen) == 1, f"a running trace goes to a temporary file in the target's folder ({temp_seen})")
    check(p.returncode == -signal.SIGINT, f"SIGINT ends the run by that signal (rc {p.returncode})")
    check(sorted(os.listdir(d)) == before, f"SIGINT: the temporary file is removed ({sorted(os.listdir(d))})")
    check(open(keep).read() == "earlier result\n", "SIGINT: the earlier trace is untouched")
    # Success replaces the earlier file.
    rc, _, _ = run(["--quiet", "--duration", "0.1"], cwd=d, expect=0)
    header = ",".join(S.trace_columns_from_help())
    check(open(keep).read().startswith(header + "\n"), "a successful run replaces the earlier trace")
    check(sorted(os.listdir(d)) == before, "a successful run leaves no temporary file")



def group_sweep_output_errors():
    """finger_sweep's --out goes through the same writer: a FIFO (or a
    device) is refused, not replaced by the rename, and the earlier file of
    a failed sweep is kept."""
    if not S.SWEEP:
        return
    d = fresh_dir("sweep_errors")
    fifo = os.path.join(d, "pipe")
    os.mkfifo(fifo)
    keep = os.path.join(d, "finger_sweep.csv")
    with open(keep, "w") as f:
        f.write("earlier result\n")
    before = sorted(os.listdir(d))
    for args, want in ((["--out", fifo], "--out: '" + fifo + "' exists and is not a regular file"),
                       (["--out", "nofolder/x.csv"], "--out: folder 'nofolder' does not exist"),
                       (["--rtol", "2"], "--rtol: must be at least 1e-15 and below 1 (got 2)")):
        rc, out, err = S.run_exe(S.SWEEP, ["--runs", "1"] + args, cwd=d, timeout=60)
        check(rc == 2 and err == f"finger_sweep: {want}\n" and out == "",
              f"finger_sweep {args}: exit 2 with {want!r} (rc {rc}: {err!r})")
        check(sorted(os.listdir(d)) == before and open(keep).read() == "earlier result\n",
              f"finger_sweep {args}: nothing written, the earlier file kept")
    check(stat.S_ISFIFO(os.stat(fifo).st_mode), "finger_sweep --out FIFO: the FIFO is still a FIFO")
    # Interrupted sweep: its temporary file (created before the first run)
    # is removed; SIGINT stops the sweep with 130 and keeps its journal
    # (tests/reliability/sweep_resume.py checks the journal).
    p = subprocess.Popen([S.SWEEP, "--runs", "100000", "--threads", "1", "--integrator", "erk", "--quiet"], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    temp_seen = []
    for _ in range(100):  # up to 5 s for the temporary file to appear
        temp_seen = [n for n in os.listdir(d) if n.startswith(".finger_sweep.csv.") and n.endswith(".tmp")]
        if temp_seen or p.poll() is not None:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    check(len(temp_seen) == 1, f"finger_sweep: the CSV goes to a temporary file in the target's folder ({temp_seen})")
    check(p.returncode == 130, f"finger_sweep: SIGINT stops the sweep with 130 (rc {p.returncode})")
    left = sorted(n for n in os.listdir(d) if n != "finger_sweep.csv.journal")
    check(left == before and open(keep).read() == "earlier result\n",
          f"finger_sweep SIGINT: the temporary file is removed, the earlier file kept ({left})")


if __name__ == "__main__":
    sys.exit(S.main({"errors": lambda a: (group_errors(), group_sweep_output_errors())}))
