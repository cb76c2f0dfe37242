#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The fuzz inputs generated from finger_sim's option table are the ones
committed: the dictionary (keys, choices, file syntax) and all_keys.toml
(every key with its default). A new option that is not in them fails here.

    check_generated_corpus.py --exe FINGER_SIM --dict FILE --toml FILE

To regenerate: finger_sim --list-keys dict > FILE; finger_sim --list-keys toml > FILE.
"""

import argparse
import difflib
import subprocess
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--dict", required=True)
    ap.add_argument("--toml", required=True)
    a = ap.parse_args()
    failed = 0
    for fmt, path in (("dict", a.dict), ("toml", a.toml)):
        p = subprocess.run([a.exe, "--list-keys", fmt], capture_output=True, text=True, timeout=60)
        if p.returncode != 0:
            print(f"FAIL: finger_sim --list-keys {fmt}: exit {p.returncode}: {p.stderr.strip()}")
            failed += 1
            continue
        with open(path, encoding="utf-8") as f:
            committed = f.read()
        if committed != p.stdout:
            failed += 1
            print(f"FAIL: {path} differs from `finger_sim --list-keys {fmt}` (regenerate it):")
            sys.stdout.writelines(difflib.unified_diff(committed.splitlines(True), p.stdout.splitlines(True),
                                                       path, "generated"))
        else:
            print(f"{path}: as generated")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
