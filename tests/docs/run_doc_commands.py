#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Runs every shell command that README.md, docs/*.md and data/README.md show,
as written, and checks the figures tied to them (ctest `docs_commands`).

Which text is a command, and the two markers (`# not run by the docs test:
REASON` and `# expect: TEXT`), are defined in doc_commands.py; README.md,
"The documented commands are tested", says the same for a writer of docs.

The commands run one by one, in page order, each by `bash -e -o pipefail`
from the top folder of a scratch copy of the tree (the files git tracks,
copied to a temporary folder) whose `build` is a link to the real build
tree: what a command writes never lands in the source tree, and commands
of one page see each other's files (a plot reads the trace written above
it). A command fails when it exits non-zero, or when an `# expect:` line of
it is not found in its output; each failure is one line naming the doc, the
line and the command. At the end, every file the commands created in the
copy must be ignored by the tree's .gitignore (what a user's run leaves in
a clone must not show up as untracked).

Usage:
  run_doc_commands.py --source DIR --build DIR [--only TEXT] [--include-long]
                      [--list] [--keep] [--timeout S]
Exit status: 0 all passed, 1 a command or figure failed, 2 bad usage.
"""

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_commands  # noqa: E402

def doc_files(source):
    """README.md, docs/*.md and data/README.md, relative to the top folder."""
    out = ["README.md"]
    docs = os.path.join(source, "docs")
    out += sorted(os.path.join("docs", n) for n in os.listdir(docs) if n.endswith(".md"))
    out.append(os.path.join("data", "README.md"))
    return [p for p in out if os.path.isfile(os.path.join(source, p))]


def tracked_files(source):
    """The files git tracks (as in a fresh clone), or every file outside build*/ and .git."""
    p = subprocess.run(["git", "-C", source, "ls-files", "-z"], capture_output=True)
    if p.returncode == 0 and p.stdout:
        return [f for f in p.stdout.decode().split("\0") if f]
    files = []
    for root, dirs, names in os.walk(source):
        rel = os.path.relpath(root, source)
        dirs[:] = [d for d in dirs if not (rel == "." and (d.startswith("build") or d == ".git"))]
        files += [os.path.normpath(os.path.join(rel, n)) for n in names]
    return files


def make_scratch(source, build):
    scratch = tempfile.mkdtemp(prefix="fingersmc-docs-")
    files = tracked_files(source)
    for f in files:
        src = os.path.join(source, f)
        if not os.path.isfile(src):  # deleted in the work tree, not yet committed
            continue
        dst = os.path.join(scratch, f)
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)
    os.symlink(os.path.abspath(build), os.path.join(scratch, "build"))
    return scratch, set(files) | {"build"}


def new_paths(scratch, before):
    """Paths created in the copy: a new folder once, not each file in it."""
    out = []
    for root, dirs, names in os.walk(scratch):
        rel = os.path.relpath(root, scratch)
        keep = []
        for d in dirs:
            p = os.path.normpath(os.path.join(rel, d))
            if p == "build":
                continue
            if not any(f.startswith(p + os.sep) for f in before):
                out.append(p + "/")
            else:
                keep.append(d)
        dirs[:] = keep
        out += [p for p in (os.path.normpath(os.path.join(rel, n)) for n in names) if p not in before]
    return sorted(out)


def not_ignored(source, paths):
    """The paths the tree's .gitignore does not cover."""
    if not paths:
        return []
    p = subprocess.run(["git", "-C", source, "check-ignore", "--no-index", "--stdin"],
                       input="\n".join(paths) + "\n", capture_output=True, text=True)
    ignored = set(p.stdout.split("\n"))
    return [x for x in paths if x not in ignored]


def run_one(cmd, scratch, timeout):
    """Runs a command; returns (failure line or None, seconds)."""
    t0 = time.monotonic()
    try:
        p = subprocess.run(["bash", "-e", "-o", "pipefail", "-c", cmd.text], cwd=scratch,
                           stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"{cmd.where()}: {cmd.one_line()}: no end within {timeout} s", timeout
    dt = time.monotonic() - t0
    output = p.stdout.decode("utf-8", "replace")
    if p.returncode != 0:
        last = next((ln.strip() for ln in reversed(output.splitlines()) if ln.strip()), "")
        return (f"{cmd.where()}: {cmd.one_line()}: exit status {p.returncode}"
                f" (last output: {last[:200]!r})"), dt
    for line, expect in cmd.expects:
        if not doc_commands.expect_found(expect, output):
            return (f"{cmd.where()}: {cmd.one_line()}: its output lacks the figure "
                    f"'{expect}' (# expect: at line {line})"), dt
    return None, dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--source", required=True, help="top folder of the tree")
    ap.add_argument("--build", required=True, help="the build tree that build/ stands for")
    ap.add_argument("--only", default=None, help="run only commands whose doc:line or text contains this")
    ap.add_argument("--include-long", action="store_true", help="also run the commands marked long")
    ap.add_argument("--list", action="store_true", help="print the commands found and exit")
    ap.add_argument("--keep", action="store_true", help="keep the scratch copy")
    ap.add_argument("--timeout", type=float, default=600, help="seconds per command (default 600)")
    a = ap.parse_args()
    if not os.path.isdir(a.build):
        print(f"run_doc_commands.py: --build: folder '{a.build}' does not exist", file=sys.stderr)
        return 2

    commands = []
    try:
        for rel in doc_files(a.source):
            with open(os.path.join(a.source, rel), encoding="utf-8") as f:
                commands += doc_commands.extract(rel, f.read())
    except ValueError as e:
        print(f"run_doc_commands.py: {e}", file=sys.stderr)
        return 1
    if a.list:
        for c in commands:
            state = f"not run: {c.skip_reason}" if c.skip_reason else "run"
            print(f"{c.where()} [{c.kind}, {state}, {len(c.expects)} expect] {c.one_line()}")
        return 0

    scratch, before = make_scratch(a.source, a.build)
    failures, ran, skipped, t_start = [], 0, 0, time.monotonic()
    try:
        for c in commands:
            if a.only and a.only not in c.where() and a.only not in c.text:
                continue
            if c.skip_reason and not (a.include_long and c.skip_reason.startswith("long")):
                skipped += 1
                continue
            failure, dt = run_one(c, scratch, a.timeout)
            ran += 1
            print(f"{'FAIL' if failure else 'ok  '} {dt:6.1f} s  {c.where()}  {c.one_line(100)}", flush=True)
            if failure:
                failures.append(failure)
        for p in not_ignored(a.source, new_paths(scratch, before)):
            failures.append(f".gitignore: the documented commands create '{p}', which it does not cover")
    finally:
        if a.keep:
            print(f"scratch copy kept: {scratch}")
        else:
            shutil.rmtree(scratch, ignore_errors=True)
    print(f"docs commands: {ran} run, {skipped} not run (marked), {len(failures)} failed, "
          f"{time.monotonic() - t_start:.0f} s")
    for f in failures:
        print(f, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
