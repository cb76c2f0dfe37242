#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""finger_sim's --scalar and --pil options without a firmware: each bad
combination is one line naming the flag and exit 2, with no file left;
--scalar float changes the trace and --scalar double keeps it. The runs on
QEMU are the ctest tests pil_sim_* (tests/pil.cmake)."""

import os
import sys

import cli_support as S
from cli_support import check, fresh_dir, run


def bad_pil_arguments(controllers):
    """(arguments, text the one line must contain)."""
    cases = [
        (["--pil", "qemu0"], "--pil: expected qemu or serial:PATH (got 'qemu0')"),
        (["--pil", "serial:"], "--pil: expected qemu or serial:PATH"),
        (["--pil", ""], "--pil: expected qemu or serial:PATH"),
        (["--pil"], "--pil: missing value"),
        (["--pil", "serial:/dev/null", "--baud", "0"], "--baud: must be between 1 and 4000000 (got 0)"),
        (["--pil", "serial:/dev/null", "--baud", "4000001"], "--baud: must be between 1 and 4000000"),
        (["--baud", "115200"], "--baud: applies only with --pil serial:PATH"),
        (["--pil", "qemu", "--baud", "115200"], "--baud: applies only with --pil serial:PATH"),
        (["--pil", "serial:/dev/null", "--pil-image", "x.elf"], "--pil-image: applies only with --pil qemu"),
        (["--pil-timeout", "1"], "--pil-timeout: applies only with --pil"),
        (["--pil", "qemu", "--pil-timeout", "0"], "--pil-timeout: must be positive"),
        (["--pil-clock-hz", "1e6"], "--pil-clock-hz: applies only with --pil"),
        (["--pil", "qemu", "--scalar", "double"], "--scalar: the firmware computes in float"),
        (["--pil", "qemu", "--pil-image", "no-such.elf"], "--pil-image: no-such.elf is not a file"),
        (["--scalar", "half"], "--scalar: "),
    ]
    for c in controllers:
        if c != "smc":
            cases.append((["--pil", "qemu", "--controller", c],
                          f"--pil: the firmware runs the paper's SMC (--controller smc) only, not --controller {c}"))
    return cases


def group_pil(a):
    d = fresh_dir("pil")
    keep = os.path.join(d, "finger_sim.csv")
    with open(keep, "w") as f:
        f.write("earlier result\n")
    before = sorted(os.listdir(d))
    for args, want in bad_pil_arguments(a.controllers.split(",")):
        S.check_refused(args, want, d, before, keep)

    # --scalar double is the default; float changes the controller's numbers only.
    run(["--quiet", "--out", "default.csv"], cwd=d, expect=0)
    run(["--quiet", "--scalar", "double", "--out", "double.csv"], cwd=d, expect=0)
    rc, out, _ = run(["--scalar", "float", "--out", "float.csv"], cwd=d, expect=0)
    read = lambda n: open(os.path.join(d, n), "rb").read()
    check(read("default.csv") == read("double.csv"), "--scalar double writes the default trace byte for byte")
    check(read("default.csv") != read("float.csv"), "--scalar float changes the trace")
    check(read("float.csv").split(b"\n")[0] == read("default.csv").split(b"\n")[0],
          "--scalar float keeps the trace's columns (no fw_step_cycles without --pil)")
    check("smc controller (float)" in out, f"the summary names the float controller ({out.splitlines()[0]!r})")
    # Float rounding is a small disturbance the loop rejects: the
    # trajectories stay within 1e-5 rad (docs/embedded.md measures 2e-8
    # between float controllers; float against double is larger but small).
    _, _, dc, _ = S.read_trace(os.path.join(d, "default.csv"))
    _, _, fc, _ = S.read_trace(os.path.join(d, "float.csv"))
    worst = max(abs(x - y) for j in (1, 2, 3) for x, y in zip(dc[f"theta_{j}"], fc[f"theta_{j}"]))
    check(0 < worst < 1e-5, f"--scalar float: theta within 1e-5 rad of double's, not equal (max {worst:.3g})")


if __name__ == "__main__":
    sys.exit(S.main({"pil": group_pil}))
