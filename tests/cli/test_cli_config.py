#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""finger_sim --config FILE: the same run as the flags, paths relative to
the file, the command line overriding it, and errors naming file:line."""

import os
import shutil
import sys

import cli_support as S
from cli_support import check, fresh_dir, read_trace, run


def group_config():
    d = fresh_dir("config")
    args = ["--fault-mu", "1e-3", "--lambda", "40,50,60", "--duration", "0.7", "--gravity", "0,-5"]
    run(args + ["--out", "flags.csv", "--quiet"], cwd=d, expect=0)
    with open(os.path.join(d, "run.toml"), "w") as f:
        f.write("# the same run as flags\n"
                "fault_mu = 1e-3          # underscores are accepted\n"
                "lambda = [40, 50, 60]\n"
                "duration = 0.7\n"
                "gravity = \"0,-5\"\n"
                "out = \"from_config.csv\"\n"
                "quiet = true\n")
    run(["--config", "run.toml"], cwd=d, expect=0)
    a = open(os.path.join(d, "flags.csv"), "rb").read()
    b_path = os.path.join(d, "from_config.csv")
    if check(os.path.isfile(b_path), "--config: out = relative to the config file's folder"):
        check(a == open(b_path, "rb").read(), "--config run.toml gives the byte-identical trace of the same flags")
    # Relative paths are relative to the config file, not the working folder.
    sub = os.path.join(d, "cfgdir")
    os.makedirs(sub)
    shutil.copy(os.path.join(d, "run.toml"), os.path.join(sub, "run.toml"))
    run(["--config", os.path.join("cfgdir", "run.toml")], cwd=d, expect=0)
    check(os.path.isfile(os.path.join(sub, "from_config.csv")), "--config cfgdir/run.toml writes cfgdir/from_config.csv")
    # The command line overrides the file.
    run(["--config", "run.toml", "--duration", "0.3", "--out", "override.csv"], cwd=d, expect=0)
    n = len(open(os.path.join(d, "override.csv")).read().splitlines()) - 1
    check(n == 301, f"--duration on the command line overrides the file's (got {n} rows)")
    # --fault-mu on the command line undoes no-fault in the file.
    with open(os.path.join(d, "nofault.toml"), "w") as f:
        f.write("no-fault = true\nquiet = true\n")
    run(["--config", "nofault.toml", "--out", "nf.csv"], cwd=d, expect=0)
    run(["--config", "nofault.toml", "--fault-mu", "1e-3", "--out", "nf_mu.csv"], cwd=d, expect=0)
    nf = read_trace(os.path.join(d, "nf.csv"))[2]["tau_fault_2"]
    mu = read_trace(os.path.join(d, "nf_mu.csv"))[2]["tau_fault_2"]
    check(all(v == 0 for v in nf) and any(v != 0 for v in mu), "no-fault in the file; --fault-mu on the command line wins")
    # The baselines' gains from a file equal the same flags (byte-identical traces).
    pid_args = ["--controller", "pid", "--pid-kp", "0.1,0.015,0.004", "--pid-no-gravity-ff", "--duration", "0.3"]
    run(pid_args + ["--out", "pid_flags.csv", "--quiet"], cwd=d, expect=0)
    with open(os.path.join(d, "pid.toml"), "w") as f:
        f.write("controller = pid\npid_kp = [0.1, 0.015, 0.004]\npid-no-gravity-ff = true\nduration = 0.3\n"
                "out = pid_file.csv\nquiet = true\n")
    run(["--config", "pid.toml"], cwd=d, expect=0)
    if check(os.path.isfile(os.path.join(d, "pid_file.csv")), "--config pid.toml writes its trace"):
        check(open(os.path.join(d, "pid_flags.csv"), "rb").read() == open(os.path.join(d, "pid_file.csv"), "rb").read(),
              "--config with pid gains gives the byte-identical trace of the same flags")
    # Errors name file:line and key.
    cases = [
        ("ctc-kp = 100\n", "bad.toml:1: field 'ctc-kp': does not apply to --controller smc"),
        ("dt = -1\n", "bad.toml:1: field 'dt': must be positive"),
        ("# c\n\nbogus = 1\n", "bad.toml:3: field 'bogus': unknown key"),
        ("dt = 0.001\ndt = 0.002\n", "bad.toml:2: field 'dt': given twice"),
        ("[section]\n", "bad.toml:1: sections are not supported"),
        ("just words\n", "bad.toml:1: expected 'key = value'"),
        ("lambda = [1, 2\n", "bad.toml:1: field 'lambda': missing closing ']'"),
        ("dt =\n", "bad.toml:1: field 'dt': missing value"),
        ("config = other.toml\n", "bad.toml:1: field 'config': a config file cannot include another one"),
        ("no-fault = maybe\n", "bad.toml:1: field 'no-fault': expected true or false"),
        ("no-fault = true\nfault-mu = 1e-3\n", "bad.toml:1: field 'no-fault': conflicts with fault-mu"),
        ("dt = 1\x00\n", "bad.toml:1: binary data"),
    ]
    for text, want in cases:
        with open(os.path.join(d, "bad.toml"), "w") as f:
            f.write(text)
        before = sorted(os.listdir(d))
        rc, out, err = run(["--config", "bad.toml"], cwd=d)
        check(rc == 2 and err == f"finger_sim: {err[12:]}" and err.count("\n") == 1 and want in err,
              f"config {text!r}: exit 2 with one line containing {want!r} (rc {rc}: {err!r})")
        check(sorted(os.listdir(d)) == before, f"config {text!r}: no file written")



if __name__ == "__main__":
    sys.exit(S.main({"config": lambda a: group_config()}))
