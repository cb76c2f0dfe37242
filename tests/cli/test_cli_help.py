#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""--help and --version of finger_sim (and finger_sweep's --help where
they share its layout): every flag listed with its default, the text
wrapped to the terminal's width, the sections in order, defaults in
shortest form, and the domain --help shows being the one checked."""

import os
import re
import sys

import cli_support as S
from cli_support import check, fresh_dir, run


def group_help():
    rc, out, err = run(["--help"], expect=0)
    flags = ["--reference", "--out", "--duration", "--dt", "--lambda", "--gamma", "--filter-tau", "--fault-mu",
             "--fault-time", "--no-fault", "--friction", "--init-ueq", "--model-scale", "--gravity", "--controller",
             "--integrator", "--rtol", "--atol", "--erk-steps", "--etd-steps", "--boundary-layer", "--ctc-kp", "--ctc-kd", "--pid-kp", "--pid-ki",
             "--pid-kd", "--pid-integral-limit", "--pid-no-gravity-ff",
             "--config", "--fit-order", "--quiet", "--version", "--help"]
    for f in flags:
        check(f in out, f"--help lists {f}")
    # Every flag with a value states its default.
    for f in flags[:-3]:
        if f in ("--no-fault", "--quiet", "--config", "--pid-no-gravity-ff"):
            continue
        text = out[out.index(f):]
        nxt = min([text.find("\n  --", 1)] + [len(text)])
        check("Default" in text[:nxt], f"--help gives the default of {f}")
    for word in ("EXIT STATUS", "CONFIG FILE", "t_k = k dt"):
        check(word in out, f"--help explains '{word}'")
    rc, out, err = run(["--version"], expect=0)
    check(out.startswith("finger_sim ") and out.strip() != "finger_sim", f"--version prints a version (got {out!r})")



def help_at(exe, columns):
    """--help with COLUMNS set (stdout is a pipe here, so COLUMNS decides)."""
    env = dict(os.environ, COLUMNS=str(columns))
    rc, out, err = S.run_exe(exe, ["--help"], env=env, timeout=60)
    check(rc == 0 and err == "", f"{os.path.basename(exe)} --help at {columns} columns: exit 0 (rc {rc}: {err!r})")
    return out


def option_text(out, flag):
    """The help entry of a flag: from '  --flag' to the next entry or heading."""
    m = re.search(r"^  " + re.escape(flag) + r"\b(.*?)(?=^  -|^\S|\Z)", out, re.S | re.M)
    return " ".join(m.group(1).split()) if m else ""


def group_wrapped_help():
    """No line wider than the width (COLUMNS 60 and 120), the width used
    (a wide terminal gets long lines), nothing lost by wrapping, and without
    COLUMNS, on a pipe, 80 columns."""
    programs = [S.EXE] + ([S.SWEEP] if S.SWEEP else [])
    for exe in programs:
        name = os.path.basename(exe)
        texts = {}
        for columns in (60, 120):
            out = texts[columns] = help_at(exe, columns)
            wide = [ln for ln in out.splitlines() if len(ln) > columns]
            check(not wide, f"{name} --help at COLUMNS={columns}: no line over {columns} ({wide[:2]})")
        check(max(len(ln) for ln in texts[120].splitlines()) > 100,
              f"{name} --help at COLUMNS=120 uses the width (lines over 100 characters)")
        # The same words in the same order, whatever the width.
        check(texts[60].split() == texts[120].split(), f"{name} --help: wrapping at 60 and 120 loses no word")
        env = {k: v for k, v in os.environ.items() if k != "COLUMNS"}
        rc, out, _ = S.run_exe(exe, ["--help"], env=env, timeout=60)
        check(max(len(ln) for ln in out.splitlines()) <= 80, f"{name} --help without COLUMNS on a pipe: 80 columns")


def group_help_order_and_defaults():
    out = help_at(S.EXE, 100)
    headings = [ln for ln in out.splitlines() if ln in ("RUN", "CONTROLLER", "PLANT AND INTEGRATOR", "FAULT", "OUTPUT")]
    check(headings == ["RUN", "CONTROLLER", "PLANT AND INTEGRATOR", "FAULT", "OUTPUT"],
          f"--help groups the options: run, controller, plant and integrator, fault, output ({headings})")
    pos = {f: out.find("\n  " + f + " ") for f in ("--rtol", "--atol", "--erk-steps", "--integrator")}
    check(pos["--integrator"] < pos["--rtol"] < pos["--atol"] < pos["--erk-steps"],
          f"--integrator, --rtol, --atol, then --erk-steps ({pos})")
    # Defaults in shortest round-trip form without a padded exponent: the
    # library's Kd (3e-3, 3e-4, 4e-5) prints as 0.003,3e-4,4e-5.
    check("Default: 0.003,3e-4,4e-5" in option_text(out, "--pid-kd"),
          f"--pid-kd default in shortest form ({option_text(out, '--pid-kd')!r})")
    padded = re.findall(r"\d[eE][-+]0\d", out)
    check(not padded, f"--help prints no zero-padded exponent ({padded})")


def group_domains_checked():
    """The domain --help shows for --rtol is the one the program checks:
    its edges are accepted and refused as shown, naming --rtol, in both programs."""
    for exe in [S.EXE] + ([S.SWEEP] if S.SWEEP else []):
        name = os.path.basename(exe)
        text = option_text(help_at(exe, 100), "--rtol")
        m = re.search(r"([0-9.e+-]+) <= R < ([0-9.e+-]+)", text)
        if not check(m is not None, f"{name} --help gives --rtol's domain as LO <= R < HI ({text!r})"):
            continue
        lo, hi = m.group(1), m.group(2)
        d = fresh_dir("domain_" + name)
        short = ["--duration", "0.01", "--quiet"] + (["--runs", "1", "--threads", "1"] if exe == S.SWEEP else [])
        for value, ok in ((lo, True), (hi, False), ("2", False), ("0", False), (repr(float(lo) / 10), False)):
            rc, out, err = S.run_exe(exe, short + ["--rtol", value], cwd=d, timeout=120)
            if ok:
                check(rc == 0, f"{name} --rtol {value} (the lower edge {lo} shown): accepted (rc {rc}: {err.strip()})")
            else:
                check(rc == 2 and err.startswith(name + ": --rtol: ") and err.count("\n") == 1,
                      f"{name} --rtol {value}: refused with one line naming --rtol (rc {rc}: {err!r})")


if __name__ == "__main__":
    sys.exit(S.main({"help": lambda a: (group_help(), group_wrapped_help(), group_help_order_and_defaults(),
                                               group_domains_checked())}))
