#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Bad input through the real command-line programs: each case gives one
line, exit status 2, and touches no file.

Every case runs finger_sim (or finger_sweep) in a fresh scratch folder that
holds a pre-existing output file, and checks that:
  - the exit status is 2,
  - stderr is exactly one line, "<program>: <message>", at most
    MAX_MESSAGE characters of printable text, matching the case's pattern
    (which names the flag, or the file:line and field),
  - stdout is empty,
  - no file appeared, vanished or changed in the scratch folder (the
    pre-existing output keeps its bytes; no temporary file is left),
  - the program ended within TIMEOUT_S seconds (never hang silently).
Positive controls (valid runs that must succeed and do overwrite the output)
show that the checks can fail.

Usage: bad_input_cli.py --finger-sim EXE [--finger-sweep EXE] --data CSV
                        --scratch DIR [--only SUBSTRING] [--list]
"""

import argparse
import os
import random
import re
import shutil
import subprocess
import sys
import time

# The one line names what and where; a message longer than this is a dump
# of the input (a whole header, a whole file), not a message.
MAX_MESSAGE = 300
# Every bad input is refused before any simulation runs: a few seconds at
# most even under the sanitizers; a hang is a failure.
TIMEOUT_S = 60
SENTINEL = b"an earlier output that must survive a failed run\n"

HEADER = "t_s,mcp_deg,pip_deg,dip_deg\n"


def rows(n, start=0.0, step=0.08):
    return "".join("%.3f,%d,%d,%d\n" % (start + k * step, 10 + k, 15 + k, 5 + k) for k in range(n))


def garbage(n, seed):
    rng = random.Random(seed)
    return bytes(rng.getrandbits(8) for _ in range(n))


# Files a case may name: {name: bytes}. Built once, written into each
# case's scratch folder.
def make_files():
    f = {}
    f["empty.csv"] = b""
    f["header_only.csv"] = HEADER.encode()
    f["comments_only.csv"] = b"# nothing but a comment\n\n# and another\n"
    f["garbage.bin"] = garbage(4096, 1)
    # Binary garbage without a newline: the first "line" is the whole file.
    f["garbage_one_line.bin"] = bytes(b if b not in (10, 13) else 0x41 for b in garbage(200000, 2))
    # A header of a million fields (a wrong file, e.g. a one-line export).
    f["huge_header.csv"] = (b"x," * 1000000) + b"\n0,1,2,3\n"
    # A huge file of bad rows: refused at its first bad row, quickly.
    f["huge_bad.csv"] = (HEADER + "0,1,2,3\n" + "0.1,1,2\n" * 3000000).encode()
    f["non_monotonic.csv"] = (HEADER + "0,1,2,3\n0.08,1,2,3\n0.04,1,2,3\n" + rows(8, 0.2)).encode()
    f["duplicate_time.csv"] = (HEADER + "0,1,2,3\n0.08,1,2,3\n0.08,1,2,3\n" + rows(8, 0.2)).encode()
    f["too_few_fields.csv"] = (HEADER + rows(3) + "0.24,1,2\n" + rows(6, 0.32)).encode()
    f["too_many_fields.csv"] = (HEADER + rows(3) + "0.24,1,2,3,4\n" + rows(6, 0.32)).encode()
    f["missing_column.csv"] = ("t_s,mcp_deg,pip_deg\n" + "0,1,2\n" * 3).encode()
    f["duplicate_column.csv"] = ("t_s,mcp_deg,pip_deg,dip_deg,pip_deg\n" + "0,1,2,3,4\n").encode()
    f["nan_value.csv"] = (HEADER + rows(4) + "0.32,nan,2,3\n" + rows(4, 0.4)).encode()
    f["inf_value.csv"] = (HEADER + rows(4) + "0.32,1,inf,3\n" + rows(4, 0.4)).encode()
    f["text_value.csv"] = (HEADER + rows(4) + "0.32,1,2,three\n" + rows(4, 0.4)).encode()
    f["huge_value.csv"] = (HEADER + rows(4) + "0.32,1e999,2,3\n" + rows(4, 0.4)).encode()
    f["empty_value.csv"] = (HEADER + rows(4) + "0.32,,2,3\n" + rows(4, 0.4)).encode()
    f["too_few_samples.csv"] = (HEADER + rows(5)).encode()
    # Config files (finger_sim --config).
    f["unknown_key.toml"] = b"dt = 0.001\nspeed = 3\n"
    f["bad_value.toml"] = b"# comment\n\ndt = fast\n"
    f["nan_value.toml"] = b"fault-mu = nan\n"
    f["negative.toml"] = b"duration = -1\n"
    f["twice.toml"] = b"dt = 0.001\ndt = 0.002\n"
    f["section.toml"] = b"[sim]\ndt = 0.001\n"
    f["no_equals.toml"] = b"dt 0.001\n"
    f["no_value.toml"] = b"dt =\n"
    f["open_quote.toml"] = b'reference = "data.csv\n'
    f["nul.toml"] = b"dt = 0.0\x0001\n"
    f["nested.toml"] = b'config = "other.toml"\n'
    f["conflict.toml"] = b"no-fault = true\nfault-mu = 1e-3\n"
    f["absurd_size.toml"] = b"duration = 1e6\n"
    f["garbage.toml"] = garbage(4096, 3)
    f["huge.toml"] = b"# padding\n" * 200000
    f["empty_ref.toml"] = b'reference = "empty.csv"\n'
    return f


# A case: (name, program, args, pattern). The pattern is a regular
# expression searched in the message after "<program>: ". {dir} in args
# stands for the scratch folder.
def finger_sim_cases():
    # The groups are concatenated in a fixed order so that --list and the
    # run report keep the same case order.
    return (sim_numeric_flag_cases() + sim_erk_steps_cases() + sim_baseline_gain_cases() + sim_choice_flag_cases()
            + sim_absurd_size_cases() + sim_reference_file_cases() + sim_output_path_cases() + sim_flag_syntax_cases()
            + sim_config_file_cases())


# Numeric flags given a value out of their domain or not a number at all.
def sim_numeric_flag_cases():
    c = []
    numeric = {
        # flag: invalid values (values the flag accepts, e.g. 0 for
        # --filter-tau, are not bad input and not listed)
        "duration": ["0", "-1", "nan", "inf", "-inf", "1e999", "abc", "", "0x10", "1.5s"],
        "dt": ["0", "-1", "nan", "inf", "-inf", "1e999", "abc", "", "-0"],
        "lambda": ["0", "-1", "nan", "inf", "1,2", "1,2,3,4", "1,,3", "abc"],
        "gamma": ["0", "-1", "nan", "inf", "1,2", "200,400,-600"],
        "filter-tau": ["-1", "nan", "inf", "-1e-9"],
        "fault-mu": ["-1", "nan", "inf", "-inf"],
        "fault-time": ["-1", "nan", "inf"],
        "model-scale": ["0", "-1", "nan", "inf"],
        "gravity": ["nan,0", "0,inf", "1", "1,2,3", "abc,def"],
        "rtol": ["0", "-1", "nan", "inf"],
        "atol": ["0", "-1", "nan", "inf"],
        "fit-order": ["-1", "11", "1.5", "nan", "abc", "99999999999999999999"],
    }
    for flag, values in numeric.items():
        for v in values:
            c.append(("--%s %r" % (flag, v), "sim", ["--%s" % flag, v], r"^--%s\b" % re.escape(flag)))
    return c


# --erk-steps and --etd-steps: bad counts with their own integrator, and
# the flag given to an integrator it does not apply to.
def sim_erk_steps_cases():
    c = []
    for v in ["-1", "100001", "1.5", "nan", "abc", ""]:
        c.append(("--integrator erk --erk-steps %r" % v, "sim", ["--integrator", "erk", "--erk-steps", v],
                  r"^--erk-steps\b"))
    c.append(("--erk-steps with cvode", "sim", ["--erk-steps", "8"], r"^--erk-steps: does not apply"))
    for v in ["0", "-1", "100001", "1.5", "nan", ""]:
        c.append(("--integrator etd --etd-steps %r" % v, "sim", ["--integrator", "etd", "--etd-steps", v],
                  r"^--etd-steps\b"))
    c.append(("--etd-steps with erk", "sim", ["--integrator", "erk", "--etd-steps", "4"],
              r"^--etd-steps: does not apply"))
    return c


# The baselines' gains: bad values with their own controller, and any value
# with the default controller, which they do not apply to.
def sim_baseline_gain_cases():
    c = []
    # The baselines' gains, each with the controller it belongs to (PID gains
    # may be 0: a P, PI or PD controller is valid input).
    baseline = {
        ("boundary-layer", "smc-model"): ["0", "-1", "nan", "inf", "1,2", "abc"],
        ("ctc-kp", "ctc"): ["0", "-1", "nan", "inf", "1,2,3,4"],
        ("ctc-kd", "ctc"): ["0", "-1", "nan", "1,,3"],
        ("pid-kp", "pid"): ["-1", "nan", "inf", "1,2"],
        ("pid-ki", "pid"): ["-1", "nan", "0.1,-0.1,0.1"],
        ("pid-kd", "pid"): ["-1e-9", "inf", "abc"],
        ("pid-integral-limit", "pid"): ["-1", "nan", "inf"],
    }
    for (flag, kind), values in baseline.items():
        for v in values:
            c.append(("--controller %s --%s %r" % (kind, flag, v), "sim", ["--controller", kind, "--%s" % flag, v],
                      r"^--%s\b" % re.escape(flag)))
        c.append(("--%s with --controller smc" % flag, "sim", ["--%s" % flag, "1"],
                  r"^--%s: does not apply to --controller smc" % re.escape(flag)))
    return c


# Flags that take one of a fixed set of names.
def sim_choice_flag_cases():
    c = []
    for flag in ["controller", "integrator", "friction", "init-ueq"]:
        c.append(("--%s bogus" % flag, "sim", ["--%s" % flag, "bogus"], r"^--%s: expected one of" % flag))
    return c


# Absurd sizes: refused with the estimate (samples, size, time).
def sim_absurd_size_cases():
    c = []
    for name, args in [
        ("dt 1e-12", ["--dt", "1e-12"]),
        ("dt 1e-300", ["--dt", "1e-300"]),
        ("dt 5e-324 (denormal)", ["--dt", "5e-324"]),
        ("duration 1e9", ["--duration", "1e9"]),
        ("duration 1e300 dt 1e-300", ["--duration", "1e300", "--dt", "1e-300"]),
    ]:
        # The estimate (trace size and time) where the sample count is a
        # number; "too many samples to count" where it overflows.
        c.append(("absurd size: " + name, "sim", args,
                  r"^--(dt|duration): .*(samples.*GB.* h\b|too many samples to count).*limit"))
    c.append(("dt longer than duration", "sim", ["--dt", "2"], r"^--dt: .*longer than the duration"))
    return c


# Reference files.
def sim_reference_file_cases():
    c = []
    ref = [
        ("empty.csv", r"^{dir}/empty\.csv: .*empty"),
        ("header_only.csv", r"^{dir}/header_only\.csv:1: .*no data rows"),
        ("comments_only.csv", r"^{dir}/comments_only\.csv: .*(empty|no header)"),
        ("garbage.bin", r"^{dir}/garbage\.bin:\d+: "),
        ("garbage_one_line.bin", r"^{dir}/garbage_one_line\.bin:1: "),
        ("huge_header.csv", r"^{dir}/huge_header\.csv:1: field 't_s': missing column"),
        ("huge_bad.csv", r"^{dir}/huge_bad\.csv:3: .*expected 4 fields.*found 3"),
        ("non_monotonic.csv", r"^{dir}/non_monotonic\.csv:4: field 't_s': .*not after.*line 3"),
        ("duplicate_time.csv", r"^{dir}/duplicate_time\.csv:4: field 't_s': .*not after"),
        ("too_few_fields.csv", r"^{dir}/too_few_fields\.csv:5: .*expected 4 fields.*found 3"),
        ("too_many_fields.csv", r"^{dir}/too_many_fields\.csv:5: .*expected 4 fields.*found 5"),
        ("missing_column.csv", r"^{dir}/missing_column\.csv:1: field 'dip_deg': missing column"),
        ("duplicate_column.csv", r"^{dir}/duplicate_column\.csv:1: field 'pip_deg': .*twice"),
        ("nan_value.csv", r"^{dir}/nan_value\.csv:6: field 'mcp_deg': .*(finite|number)"),
        ("inf_value.csv", r"^{dir}/inf_value\.csv:6: field 'pip_deg': .*(finite|number)"),
        ("text_value.csv", r"^{dir}/text_value\.csv:6: field 'dip_deg': not a number"),
        ("huge_value.csv", r"^{dir}/huge_value\.csv:6: field 'mcp_deg': .*range"),
        ("empty_value.csv", r"^{dir}/empty_value\.csv:6: field 'mcp_deg': empty"),
        ("too_few_samples.csv", r"^{dir}/too_few_samples\.csv: .*5 samples.*order 6"),
        ("missing.csv", r"^{dir}/missing\.csv: .*(cannot open|No such file)"),
        (".", r"^{dir}/\.: .*directory"),
    ]
    for fname, pattern in ref:
        c.append(("--reference " + fname, "sim", ["--reference", "{dir}/" + fname], pattern))
    c.append(("--reference ''", "sim", ["--reference", ""], r"^(--reference|: ).*"))
    return c


# Output paths.
def sim_output_path_cases():
    c = []
    c.append(("--out is a directory", "sim", ["--duration", "0.01", "--out", "{dir}"], r"^--out: .*directory"))
    c.append(("--out in a missing folder", "sim", ["--duration", "0.01", "--out", "{dir}/no/such/folder/x.csv"],
              r"^--out: .*(does not exist|No such file)"))
    c.append(("--out ''", "sim", ["--out", ""], r"^--out: "))
    return c


# Flags themselves.
def sim_flag_syntax_cases():
    c = []
    c.append(("unknown flag", "sim", ["--bogus"], r"--bogus"))
    c.append(("unknown flag with value", "sim", ["--speed", "3"], r"--speed"))
    c.append(("positional argument", "sim", ["stray"], r"stray"))
    c.append(("repeated flag", "sim", ["--dt", "0.001", "--dt", "0.002"], r"^--dt: given more than once"))
    c.append(("repeated switch", "sim", ["--no-fault", "--no-fault"], r"^--no-fault: given more than once"))
    c.append(("missing value", "sim", ["--dt"], r"--dt"))
    c.append(("flag with =value", "sim", ["--no-fault=false"], r"no-fault"))
    c.append(("no-fault with fault-mu", "sim", ["--no-fault", "--fault-mu", "1e-3"], r"^--no-fault: conflicts with --fault-mu"))
    return c


# Config files.
def sim_config_file_cases():
    c = []
    cfg = [
        ("unknown_key.toml", r"^{dir}/unknown_key\.toml:2: field 'speed': unknown key"),
        ("bad_value.toml", r"^{dir}/bad_value\.toml:3: field 'dt': expected a number"),
        ("nan_value.toml", r"^{dir}/nan_value\.toml:1: field 'fault-mu': .*finite"),
        ("negative.toml", r"^{dir}/negative\.toml:1: field 'duration': must be positive"),
        ("twice.toml", r"^{dir}/twice\.toml:2: field 'dt': given twice \(first on line 1\)"),
        ("section.toml", r"^{dir}/section\.toml:1: sections are not supported"),
        ("no_equals.toml", r"^{dir}/no_equals\.toml:1: expected 'key = value'"),
        ("no_value.toml", r"^{dir}/no_value\.toml:1: field 'dt': missing value"),
        ("open_quote.toml", r"^{dir}/open_quote\.toml:1: field 'reference': missing closing"),
        ("nul.toml", r"^{dir}/nul\.toml:1: binary data"),
        ("nested.toml", r"^{dir}/nested\.toml:1: field 'config': .*cannot include"),
        ("conflict.toml", r"^{dir}/conflict\.toml:1: field 'no-fault': conflicts with fault-mu"),
        ("absurd_size.toml", r"^{dir}/absurd_size\.toml:1: field 'duration': .*samples.*limit"),
        ("garbage.toml", r"^{dir}/garbage\.toml:\d+: "),
        ("huge.toml", r"^--config: .*huge\.toml.* bytes; a config file is at most 1 MiB"),
        ("empty_ref.toml", r"^{dir}/empty\.csv: .*empty"),
        ("missing.toml", r"^--config: cannot read .*missing\.toml"),
        (".", r"^--config: .* is a directory"),
    ]
    for fname, pattern in cfg:
        c.append(("--config " + fname, "sim", ["--config", "{dir}/" + fname], pattern))
    c.append(("--config twice", "sim", ["--config", "{dir}/twice.toml", "--config", "{dir}/twice.toml"],
              r"^--config: .*(more than once|At Most 1)"))
    return c


def finger_sweep_cases():
    c = []
    numeric = {
        "runs": ["0", "-1", "1.5", "abc", "", "1e3", "99999999999", "18446744073709551616"],
        "first-run": ["-1", "abc", "1.5"],
        "seed": ["-1", "abc", "18446744073709551616", "1.5"],
        "threads": ["0", "-1", "2000", "abc"],
        "duration": ["0", "-1", "nan", "inf", "1e999"],
        "dt": ["0", "-1", "nan", "inf", "-inf"],
        "rtol": ["0", "-1", "nan"],
        "atol": ["0", "inf"],
        "model-error": ["-0.1", "1", "1.5", "nan", "inf"],
        "fault-mu": ["-1", "nan", "2e-3,1e-3", "1,2,3", "1e-3,inf", ","],
        "fault-time": ["-1", "0.6,0.4", "nan,1"],
        "angle-noise": ["-1", "nan", "inf", "0.1,0.01"],
        "rate-noise": ["-1", "inf"],
        "quantum": ["-1e-3", "nan"],
        "delay-probability": ["-0.5", "1.5", "nan"],
        "force-limit": ["0", "-1", "nan", "inf", "0,5"],
        "bounds": ["0,1,1", "1,2", "1,2,3,4", "nan,1,1", "-1,1,1"],
    }
    for flag, values in numeric.items():
        for v in values:
            c.append(("sweep --%s %r" % (flag, v), "sweep", ["--%s" % flag, v], r"^--%s\b" % re.escape(flag)))
    for v in ["-1", "100001", "1.5", "nan", "abc", ""]:
        c.append(("sweep --integrator erk --erk-steps %r" % v, "sweep",
                  ["--integrator", "erk", "--erk-steps", v], r"^--erk-steps\b"))
    c.append(("sweep --erk-steps with cvode", "sweep", ["--integrator", "cvode", "--erk-steps", "8"],
              r"^--erk-steps: does not apply"))
    c.append(("sweep --etd-steps 0", "sweep", ["--integrator", "etd", "--etd-steps", "0"], r"^--etd-steps\b"))
    c.append(("sweep --etd-steps with erk", "sweep", ["--integrator", "erk", "--etd-steps", "4"],
              r"^--etd-steps: does not apply"))
    c.append(("sweep --erk-steps with the default etd", "sweep", ["--erk-steps", "8"], r"^--erk-steps: does not apply"))
    for flag in ["controller", "integrator"]:
        c.append(("sweep --%s bogus" % flag, "sweep", ["--%s" % flag, "bogus"], r"^--%s: expected one of" % flag))
    c.append(("sweep absurd size: dt 1e-12", "sweep", ["--dt", "1e-12"], r"^--dt: .*samples per run.*limit"))
    c.append(("sweep absurd size: runs x samples", "sweep",
              ["--runs", "10000000", "--duration", "10", "--threads", "2"], r"^--runs: .* h on 2 threads.*limit"))
    c.append(("sweep dt longer than duration", "sweep", ["--dt", "2"], r"^--dt: .*longer than the duration"))
    c.append(("sweep --out is a directory", "sweep", ["--runs", "1", "--out", "{dir}"], r"^--out: .*directory"))
    c.append(("sweep --out in a missing folder", "sweep", ["--runs", "1", "--out", "{dir}/no/such/x.csv"],
              r"^--out: .*does not exist"))
    for fname, pattern in [
        ("empty.csv", r"^{dir}/empty\.csv: .*empty"),
        ("garbage.bin", r"^{dir}/garbage\.bin:\d+: "),
        ("non_monotonic.csv", r"^{dir}/non_monotonic\.csv:4: field 't_s'"),
        ("too_few_samples.csv", r"^{dir}/too_few_samples\.csv: .*order 6"),
        ("missing.csv", r"^{dir}/missing\.csv: "),
    ]:
        c.append(("sweep --reference " + fname, "sweep", ["--runs", "1", "--reference", "{dir}/" + fname], pattern))
    c.append(("sweep unknown flag", "sweep", ["--bogus"], r"--bogus"))
    c.append(("sweep repeated flag", "sweep", ["--runs", "1", "--runs", "2"], r"^--runs: given more than once"))
    c.append(("sweep no-fault with fault-mu", "sweep", ["--no-fault", "--fault-mu", "1e-3"],
              r"^--no-fault: conflicts with --fault-mu"))
    return c


def snapshot(folder):
    """{relative path: bytes} of every file under folder."""
    out = {}
    for root, _dirs, files in os.walk(folder):
        for name in files:
            p = os.path.join(root, name)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, folder)] = fh.read()
    return out


def prepare(scratch, files):
    if os.path.exists(scratch):
        shutil.rmtree(scratch)
    os.makedirs(scratch)
    for name, data in files.items():
        with open(os.path.join(scratch, name), "wb") as fh:
            fh.write(data)
    # The output a failed run must keep (the default --out of each program,
    # run with the scratch folder as its working directory).
    for out in ("finger_sim.csv", "finger_sweep.csv", "out.csv"):
        with open(os.path.join(scratch, out), "wb") as fh:
            fh.write(SENTINEL)


def run(exe, args, cwd):
    start = time.monotonic()
    try:
        p = subprocess.run([exe] + args, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                           timeout=TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return None, b"", b"", TIMEOUT_S
    return p.returncode, p.stdout, p.stderr, time.monotonic() - start


def check_case(name, exe, prog_name, args, pattern, scratch, before):
    args = [a.replace("{dir}", scratch) for a in args]
    pattern = pattern.replace("{dir}", re.escape(scratch))
    code, out, err, seconds = run(exe, args, scratch)
    problems = []
    if code is None:
        problems.append("did not end within %d s" % TIMEOUT_S)
    elif code != 2:
        problems.append("exit status %d, expected 2" % code)
    text = err.decode("utf-8", errors="replace")
    lines = text.split("\n")
    if not text.endswith("\n") or len(lines) != 2:
        problems.append("stderr is not exactly one line (%d line breaks)" % text.count("\n"))
    first = lines[0]
    prefix = prog_name + ": "
    if not first.startswith(prefix):
        problems.append("stderr does not start with %r" % prefix)
    message = first[len(prefix):] if first.startswith(prefix) else first
    if len(first) > MAX_MESSAGE:
        problems.append("message is %d characters long (at most %d)" % (len(first), MAX_MESSAGE))
    if any(ord(ch) < 0x20 or ch == "\x7f" or ch == "\ufffd" for ch in first):
        problems.append("message holds control characters or raw bytes")
    if not re.search(pattern, message):
        problems.append("message does not match %r" % pattern)
    if out:
        problems.append("stdout is not empty (%d bytes)" % len(out))
    after = snapshot(scratch)
    appeared = sorted(set(after) - set(before))
    vanished = sorted(set(before) - set(after))
    changed = sorted(k for k in set(after) & set(before) if after[k] != before[k])
    if appeared:
        problems.append("files appeared: %s" % ", ".join(appeared))
    if vanished:
        problems.append("files vanished: %s" % ", ".join(vanished))
    if changed:
        problems.append("files changed: %s" % ", ".join(changed))
    shown = first if len(first) <= 200 else first[:200] + "...(%d chars)" % len(first)
    return problems, shown, seconds


def positive_controls(sim, sweep, scratch, files):
    """Valid runs: exit 0, and the output is (over)written. Without these a
    suite that checks 'nothing changed' could pass on a program that never
    writes anything."""
    failures = []
    controls = [("sim", sim, ["--duration", "0.02", "--quiet"], "finger_sim.csv")]
    if sweep:
        controls.append(("sweep", sweep, ["--runs", "2", "--duration", "0.02", "--quiet", "--threads", "1"],
                         "finger_sweep.csv"))
    for label, exe, args, out in controls:
        prepare(scratch, files)
        code, _out, err, _s = run(exe, args, scratch)
        with open(os.path.join(scratch, out), "rb") as fh:
            data = fh.read()
        if code != 0:
            failures.append("positive control %s: exit %s: %s" % (label, code, err.decode(errors="replace")))
        elif data == SENTINEL or not data.startswith((b"t,", b"run,")):
            failures.append("positive control %s: %s was not rewritten" % (label, out))
        leftovers = [f for f in os.listdir(scratch) if ".tmp" in f]
        if leftovers:
            failures.append("positive control %s: temporary files left: %s" % (label, leftovers))
    return failures


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--finger-sim", required=True)
    ap.add_argument("--finger-sweep")
    ap.add_argument("--scratch", required=True, help="scratch folder (emptied)")
    ap.add_argument("--only", default="", help="run only the cases whose name holds this text")
    ap.add_argument("--list", action="store_true", help="list the cases and exit")
    a = ap.parse_args()

    files = make_files()
    cases = [(n, "sim", args, pat) for (n, _p, args, pat) in finger_sim_cases()]
    if a.finger_sweep:
        cases += finger_sweep_cases()
    cases = [c for c in cases if a.only in c[0]]
    if a.list:
        for c in cases:
            print(c[0])
        return 0
    a.finger_sim = os.path.abspath(a.finger_sim)
    a.finger_sweep = os.path.abspath(a.finger_sweep) if a.finger_sweep else None
    exes = {"sim": (a.finger_sim, "finger_sim"), "sweep": (a.finger_sweep, "finger_sweep")}
    scratch = os.path.abspath(a.scratch)
    failed = 0
    slowest = (0.0, "")
    for name, prog, args, pattern in cases:
        prepare(scratch, files)
        before = snapshot(scratch)
        exe, prog_name = exes[prog]
        problems, shown, seconds = check_case(name, exe, prog_name, args, pattern, scratch, before)
        slowest = max(slowest, (seconds, name))
        if problems:
            failed += 1
            print("FAIL %s\n     stderr: %s\n     %s" % (name, shown, "\n     ".join(problems)))
        else:
            print("ok   %s  ->  %s" % (name, shown))
    control_failures = positive_controls(a.finger_sim, a.finger_sweep, scratch, files) if not a.only else []
    for f in control_failures:
        print("FAIL " + f)
    shutil.rmtree(scratch, ignore_errors=True)
    print("\n%d cases, %d failed; %d positive-control failures; slowest case %.2f s (%s)"
          % (len(cases), failed, len(control_failures), slowest[0], slowest[1]))
    return 1 if failed or control_failures else 0


if __name__ == "__main__":
    sys.exit(main())
