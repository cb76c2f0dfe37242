#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""finger_sweep survives being interrupted, and splits over machines.

Each check compares bytes with an uninterrupted sweep of the same flags:

- the journal (OUT.journal) is the documented format, read independently
  here (LEN CRC BODY lines, zlib's CRC-32), and its rows are the final
  file's rows byte for byte;
- SIGKILL at seeded random points (very early: the header alone; very
  late: all runs but one), then --resume: the file equals the
  uninterrupted one, and the journal is gone;
- a journaled run is not run again: a record altered here (with a valid
  CRC) reaches the file as altered;
- SIGINT and SIGTERM: exit 130 / 143, one line with the runs kept, the
  journal kept, no temporary file; --resume completes the file;
- a torn last record (cut mid-record) and a flipped byte in the last
  record are dropped with a one-line note and redone; a flipped byte in a
  middle record is refused (exit 2, the journal and line named);
- --resume with other flags or another seed is refused naming the flag;
  without --resume an existing journal is refused; --resume of a finished
  sweep does nothing (exit 0), --resume with nothing on the disk starts;
- --shard 0/3, 1/3, 2/3 (and 7 slices given to merge out of order) merge
  into the one-machine file; slices differ in size by at most one; a shard
  resumes like a sweep; merge refuses a missing shard, an overlap, a shard
  of another seed and an altered shard, writing nothing.

Usage: sweep_resume.py --finger-sweep EXE --scratch DIR
"""

import argparse
import os
import random
import re
import shutil
import signal
import subprocess
import sys
import time
import zlib

RUNS = 120
# Short runs on CVODE (about 10 ms of CPU each: long enough that a sweep
# one run from its end is still running when the signal arrives, which the
# adaptive ERK's 2-3 ms runs were not), with the model error and a
# fault-time range drawn, so that rows differ.
FLAGS = ["--runs", str(RUNS), "--duration", "0.3", "--integrator", "cvode", "--model-error", "0.2",
         "--fault-time", "0.1,0.25", "--seed", "11", "--quiet"]

failures = []
EXE = None
D = None


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL " + what)
    else:
        print("ok   " + what)
    return cond


def path(name):
    return os.path.join(D, name)


def read(p):
    with open(p, "rb") as fh:
        return fh.read()


def write(p, data):
    with open(p, "wb") as fh:
        fh.write(data)


def sweep(extra, out, flags=None):
    p = subprocess.run([EXE] + (FLAGS if flags is None else flags) + extra + ["--out", out],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=120)
    return p.returncode, p.stdout.decode(), p.stderr.decode()


def one_line(text):
    return text.endswith("\n") and text.count("\n") == 1


def parse_journal(data):
    """(header, [(run, row)], problems) of a journal, read independently."""
    header, records, problems = None, [], []
    lines = data.split(b"\n")
    if lines[-1] != b"":
        problems.append("torn last line")
    for n, line in enumerate(lines[:-1], start=1):
        m = re.match(rb"^(\d+) ([0-9a-f]{8}) (.*)$", line, re.S)
        if not m or int(m.group(1)) != len(m.group(3)) or int(m.group(2), 16) != zlib.crc32(m.group(3)):
            problems.append("line %d: bad frame or CRC" % n)
            continue
        body = m.group(3).decode()
        if n == 1:
            if body.startswith("H finger_sweep-journal-1 "):
                header = body[len("H finger_sweep-journal-1 "):]
            else:
                problems.append("line 1 is not the header")
            continue
        r = re.match(r"^R (\d+) ((\d+),.*)$", body)
        if not r or r.group(1) != r.group(3):
            problems.append("line %d: not a run record" % n)
            continue
        records.append((int(r.group(1)), r.group(2)))
    return header, records, problems


def record_line(body):
    b = body.encode()
    return b"%d %08x " % (len(b), zlib.crc32(b)) + b + b"\n"


def digit_at(data, at):
    """The first position from `at` holding a digit (XOR 1 keeps a digit a
    digit, so the line stays well formed and only its CRC-32 changes)."""
    while not chr(data[at]).isdigit():
        at += 1
    return at


def journal_records(jp):
    try:
        return max(read(jp).count(b"\n") - 1, 0)
    except FileNotFoundError:
        return -1


def interrupt(out, target, sig, extra=(), flags=None, fresh=True):
    """Starts a sweep (fresh: without its file and journal), sends sig once
    the journal holds `target` records (0: as soon as its header is there);
    (exit status, stderr, finished before the signal)."""
    jp = out + ".journal"
    for name in (out, jp) if fresh else ():
        if os.path.exists(name):
            os.remove(name)
    p = subprocess.Popen([EXE] + (FLAGS if flags is None else flags) + list(extra) + ["--out", out],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 60
    while p.poll() is None and time.monotonic() < deadline:
        n = journal_records(jp)
        if n >= target and (target > 0 or os.path.exists(jp) and os.path.getsize(jp) > 0):
            p.send_signal(sig)
            break
        time.sleep(0.0005)
    _out, err = p.communicate(timeout=60)
    return p.returncode, err.decode(), os.path.exists(out) and not os.path.exists(jp)


def kill_points(base, rows_of):
    rng = random.Random(20261215)
    targets = [0, 1] + sorted(rng.sample(range(2, RUNS - 2), 3)) + [RUNS - 1]
    out = path("killed.csv")
    for i, target in enumerate(targets):
        for _attempt in range(3):  # a loaded machine may finish before the signal lands
            code, _err, finished = interrupt(out, target, signal.SIGKILL, ["--threads", "1"])
            if not finished:
                break
        kept = journal_records(out + ".journal")
        landed = check(code == -signal.SIGKILL and not finished and not os.path.exists(out),
                       "SIGKILL at %d journaled runs: killed mid-sweep (%d kept), no file" % (target, kept))
        _h, records, problems = parse_journal(read(out + ".journal"))
        # A record being written when SIGKILL came may be torn; every other
        # record is whole and is the uninterrupted file's row.
        whole = all(row == rows_of[run] for run, row in records)
        check(whole and len(problems) <= 1, "  journal after SIGKILL: %d whole records equal to the final rows%s"
              % (len(records), " (%s)" % problems[0] if problems else ""))
        threads = str(1 + i % 3)
        code, _o, err = sweep(["--resume", "--threads", threads], out)
        stale = [f for f in os.listdir(D) if f.startswith(".killed.csv.") and f.endswith(".tmp")]
        check(landed and code == 0 and read(out) == base and not os.path.exists(out + ".journal") and not stale,
              "  --resume --threads %s: the file equals the uninterrupted one; journal and killed temporary file "
              "removed%s" % (threads, "" if code == 0 else ": exit %d %s" % (code, err.strip())))


def signals(base):
    for sig, status in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        out = path("sig.csv")
        code, err, _f = interrupt(out, 30, sig, ["--threads", "2"])
        name = "SIGINT" if sig == signal.SIGINT else "SIGTERM"
        m = re.match(r"^finger_sweep: stopped by %s: (\d+) of %d runs kept in (\S+); .*--resume" % (name, RUNS), err)
        kept = journal_records(out + ".journal")
        temps = [f for f in os.listdir(D) if f.startswith(".sig.csv.") and f.endswith(".tmp")]
        check(code == status and one_line(err) and m and int(m.group(1)) == kept and m.group(2) == out + ".journal",
              "%s: exit %d, one line naming the %s runs kept and the journal (%r)" % (name, status, kept, err.strip()))
        check(kept > 0 and not os.path.exists(out) and not temps,
              "  %s: the journal is kept, no file and no temporary file (%s)" % (name, temps))
        code, _o, err = sweep(["--resume"], out)
        check(code == 0 and read(out) == base, "  %s then --resume: the file equals the uninterrupted one" % name)


def damaged_tails(base, rows_of, saved):
    out = path("dam.csv")
    jp = out + ".journal"
    lines = saved.split(b"\n")[:-1]
    n = len(lines)

    # A journaled run is not run again: alter one record's row, keep it valid.
    run_s, row = lines[2].split(b" ", 3)[3].decode().split(" ", 1)
    altered = row.rsplit(",", 1)[0] + ",987654"
    doctored = b"\n".join(lines[:2]) + b"\n" + record_line("R %s %s" % (run_s, altered)) + \
        b"\n".join(lines[3:]) + b"\n"
    write(jp, doctored)
    code, _o, err = sweep(["--resume"], out)
    got = read(out).decode().split("\n") if code == 0 else []
    check(code == 0 and got[1 + int(run_s)] == altered and
          all(got[1 + r] == rows_of[r] for r in range(RUNS) if r != int(run_s)),
          "a journaled run is taken from the journal, not run again (run %s's altered row is in the file)" % run_s)

    cut = saved[:len(saved) - len(lines[-1]) // 2 - 1]  # mid last record
    flipped = bytearray(saved)
    flipped[digit_at(saved, len(saved) - len(lines[-1]) // 2)] ^= 0x01  # a digit of the last row: another digit
    for label, data in (("torn last record (cut mid-record)", bytes(cut)), ("flipped byte in the last record", bytes(flipped))):
        write(jp, data)
        if os.path.exists(out):
            os.remove(out)
        # The resume is itself interrupted: the damaged record must be gone
        # from the file (truncated), not left before the new records.
        code, err, _f = interrupt(out, n + 5, signal.SIGINT, ["--resume", "--threads", "1"], fresh=False)
        code2, _o, err2 = sweep(["--resume"], out)
        check(code == 130 and err.count("\n") == 2 and "dropped a damaged last record" in err and
              "%s:%d:" % (jp, n) in err and code2 == 0 and read(out) == base,
              "%s: dropped with a one-line note, redone (through a second interruption), file equal (%r)"
              % (label, err.split("\n")[0]))

    mid = bytearray(saved)
    # A digit in the middle of the row on line n/2 + 1: only the CRC sees it.
    mid[digit_at(saved, len(b"\n".join(lines[:n // 2])) + 1 + len(lines[n // 2]) // 2)] ^= 0x01
    write(jp, bytes(mid))
    if os.path.exists(out):
        os.remove(out)
    code, _o, err = sweep(["--resume"], out)
    check(code == 2 and one_line(err) and ("%s:%d: damaged record" % (jp, n // 2 + 1)) in err and
          read(jp) == bytes(mid) and not os.path.exists(out),
          "flipped byte in a middle record: refused, exit 2, journal and line named, nothing written (%r)"
          % err.strip())


def refusals(base, saved):
    out = path("ref.csv")
    jp = out + ".journal"
    for extra, flag in ((["--duration", "0.31"], "--duration"), (["--seed", "12"], "--seed"),
                        (["--fault-time", "0.1,0.2"], "--fault-time")):
        write(jp, saved)
        if os.path.exists(out):
            os.remove(out)
        flags = [f for f in FLAGS]
        i = flags.index(extra[0])
        flags[i + 1] = extra[1]
        code, _o, err = sweep(["--resume"], out, flags)
        check(code == 2 and one_line(err) and re.search(r"another sweep: %s is '[^']*' in the journal, '%s' here"
                                                         % (flag, re.escape(extra[1])), err)
              and read(jp) == saved and not os.path.exists(out),
              "--resume with %s %s: refused naming %s, journal untouched (%r)" % (flag, extra[1], flag, err.strip()))
    write(jp, saved)
    code, _o, err = sweep([], out)
    check(code == 2 and one_line(err) and "--resume" in err and read(jp) == saved,
          "a journal without --resume: refused (exit 2), journal untouched")
    code, _o, err = sweep(["--resume"], out)
    check(code == 0 and read(out) == base and not os.path.exists(jp), "the same journal with --resume completes")
    before = os.stat(out).st_mtime_ns
    code, _o, err = sweep(["--resume"], out)
    check(code == 0 and one_line(err) and "nothing to do" in err and os.stat(out).st_mtime_ns == before,
          "--resume of a finished sweep: exit 0, a note, the file untouched (%r)" % err.strip())
    code, _o, err = sweep(["--resume"], out, [f if f != "11" else "12" for f in FLAGS])
    check(code == 2 and one_line(err) and "--seed" in err, "--resume of another seed's finished file: refused (%r)"
          % err.strip())
    os.remove(out)
    code, _o, err = sweep(["--resume"], out)
    check(code == 0 and "starts from its first run" in err and read(out) == base,
          "--resume with neither journal nor file: the sweep starts, file equal")


def shards(base):
    files = []
    for k in range(3):
        out = path("s%d.csv" % k)
        code, _o, err = sweep(["--shard", "%d/3" % k, "--threads", str(1 + k % 2)], out)
        files.append(out)
        check(code == 0, "--shard %d/3 runs (%s)" % (k, err.strip()))
    first = [read(f).split(b"\n", 1)[0].decode() for f in files]
    spans = [tuple(map(int, re.search(r" range=(\d+)\.\.(\d+) ", f).groups())) for f in first]
    check(all(f.startswith("# finger_sweep-shard-1 shard=%d/3 " % k) and " seed=11 " in f for k, f in enumerate(first))
          and spans == [(0, 39), (40, 79), (80, 119)], "shard files: a provenance line naming slice, runs, seed")
    code, _o, err = subprocess.run([EXE, "merge", "--quiet", path("m.csv")] + files, stderr=subprocess.PIPE,
                                   stdout=subprocess.PIPE).returncode, "", ""
    check(code == 0 and read(path("m.csv")) == base, "merge of shards 0/3, 1/3, 2/3 equals the one-machine file")

    seven = []
    for k in range(7):
        out = path("p%d.csv" % k)
        sweep(["--shard", "%d/7" % k], out)
        seven.append(out)
    sizes = [read(f).count(b"\n") - 2 for f in seven]
    order = seven[:]
    random.Random(7).shuffle(order)
    p = subprocess.run([EXE, "merge", path("m7.csv")] + order, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    check(p.returncode == 0 and read(path("m7.csv")) == base and max(sizes) - min(sizes) <= 1 and sum(sizes) == RUNS,
          "7 slices (sizes %s) given out of order merge into the one-machine file" % sizes)

    # A shard resumes like a sweep.
    code, _e, _f = interrupt(path("r1.csv"), 10, signal.SIGKILL, ["--shard", "1/3", "--threads", "1"])
    code2, _o, err = sweep(["--shard", "1/3", "--resume"], path("r1.csv"))
    check(code == -signal.SIGKILL and code2 == 0 and read(path("r1.csv")) == read(files[1]),
          "--shard 1/3 killed and resumed equals the uninterrupted shard file")

    sweep(["--shard", "1/3"], path("o1.csv"), [f if f != "11" else "12" for f in FLAGS])
    altered = bytearray(read(files[2]))
    altered[-5] ^= 0x01
    write(path("alt2.csv"), bytes(altered))
    for label, args, pattern in (
            ("a missing shard", [files[0], files[2]], r"runs 40\.\.79 are in none of the files \(shard 1/3 is missing\)"),
            ("an overlap", [files[0], files[1], files[1], files[2]], r"overlap"),
            ("a shard of another seed", [files[0], path("o1.csv"), files[2]], r"another sweep .*--seed is '12'"),
            ("an altered shard", [files[0], files[1], path("alt2.csv")], r"alt2\.csv: .*CRC-32"),
            ("the one-machine file", [path("m.csv")], r"not a shard file")):
        mo = path("bad_merge_%s.csv" % label.replace(" ", "_"))
        p = subprocess.run([EXE, "merge", mo] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        err = p.stderr.decode()
        check(p.returncode == 2 and one_line(err) and re.search(pattern, err) and not os.path.exists(mo) and
              not [f for f in os.listdir(D) if f.startswith(".bad_merge_") and f.endswith(".tmp")],
              "merge refuses %s: exit 2, one line, nothing written (%r)" % (label, err.strip()))


def main():
    global EXE, D
    ap = argparse.ArgumentParser()
    ap.add_argument("--finger-sweep", required=True)
    ap.add_argument("--scratch", required=True)
    a = ap.parse_args()
    EXE = os.path.abspath(a.finger_sweep)
    D = os.path.abspath(a.scratch)
    shutil.rmtree(D, ignore_errors=True)
    os.makedirs(D)
    start = time.monotonic()

    code, _o, err = sweep(["--threads", "2"], path("base.csv"))
    base = read(path("base.csv"))
    if code != 0:
        raise SystemExit("the uninterrupted sweep failed: " + err)
    rows_of = base.decode().split("\n")[1:-1]
    check(base.startswith(b"run,") and len(rows_of) == RUNS and not os.path.exists(path("base.csv.journal")),
          "uninterrupted sweep: %d rows, no provenance line, the journal removed" % RUNS)

    code, _err, _f = interrupt(path("j.csv"), 60, signal.SIGKILL, ["--threads", "2"])
    saved = read(path("j.csv.journal"))
    header, records, problems = parse_journal(saved)
    check(header is not None and " seed=11 " in header and " runs=%d " % RUNS in header and " duration=0.3 " in header
          and " shard=-" in header and "threads" not in header, "journal header names the seed and the flags")
    # Every flag that can change a row is in the identity: the flags of
    # --help but those that change no row (a new flag fails here until it
    # is added to sweep_identity.cpp or to this list).
    helptext = subprocess.run([EXE, "--help"], stdout=subprocess.PIPE).stdout.decode()
    no_row = {"help", "version", "threads", "out", "quiet", "resume", "shard"}
    flags = set(re.findall(r"^\s+(?:-\w,)?--([a-z][a-z-]*)", helptext, re.M)) - no_row
    keys = {f.split("=", 1)[0] for f in (header or "").split(" ")} | ({"no-fault"} if header else set())
    check(len(flags) > 15 and flags <= keys, "the journal's identity names every flag that changes a row (missing: %s)"
          % ", ".join(sorted(flags - keys)))
    # Drop a record torn by the kill, so that the copy is a clean journal.
    saved = saved[:saved.rfind(b"\n") + 1]
    header, records, problems = parse_journal(saved)
    check(not problems and len(records) >= 50 and all(row == rows_of[run] for run, row in records),
          "journal: %d records, each LEN CRC-32 BODY valid by zlib, rows equal to the final file's" % len(records))

    kill_points(base, rows_of)
    signals(base)
    damaged_tails(base, rows_of, saved)
    refusals(base, saved)
    shards(base)

    shutil.rmtree(D, ignore_errors=True)
    print("\n%d failures (%.1f s)" % (len(failures), time.monotonic() - start))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
