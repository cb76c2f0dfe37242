#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The rules of doc_commands.py on small pages (ctest `docs_extractor`):
what is a command and what is not, where a command starts and ends, the
skip marker, and how an `# expect:` figure matches an output."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import doc_commands as dc  # noqa: E402

FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)


PAGE = """# Page

Run `build/bin/finger_sim --help` or `build/bin/finger_sweep`; the
installed `finger_sim --no-fault` is a name, and `cmake --install build
--prefix /opt/x  # not run by the docs test: installs into /opt` is marked.

```sh
# a comment only
build/bin/finger_sim --out a.csv
# expect: max, whole run 0.0624 0.1884 0.2375
for c in smc pid; do
  build/bin/finger_sim --controller $c \\
    --out $c.csv
done  # not run by the docs test: long, 1 min
```

```cpp
build/bin/not_a_command --x
```

    M33 = k3
    scripts/plot_trace.py a.csv --outdir figs
    valgrind --tool=callgrind build/bin/finger_sim  # not run by the docs test: valgrind run

- a list item

    build/bin/in_a_list --x

Text.

```console
$ ctest --test-dir build -L docs
100% tests passed
```

```bash
#!/bin/bash
# a job script: saved, not run
exec build/bin/finger_sweep --runs 10
```
"""


def test_extraction():
    cmds = dc.extract("page.md", PAGE)
    texts = [c.one_line() for c in cmds]
    check(texts == ["build/bin/finger_sim --help",
                    "cmake --install build --prefix /opt/x",
                    "build/bin/finger_sim --out a.csv",
                    "for c in smc pid; do build/bin/finger_sim --controller $c --out $c.csv done",
                    "scripts/plot_trace.py a.csv --outdir figs",
                    "valgrind --tool=callgrind build/bin/finger_sim",
                    "ctest --test-dir build -L docs"],
          f"the commands of the page: {texts}")
    by_text = dict(zip(texts, cmds))
    c = by_text.get("build/bin/finger_sim --help")
    check(c is not None and c.line == 3 and c.kind == "inline" and c.skip_reason is None,
          "an inline command: its line, kind and no marker")
    c = by_text.get("cmake --install build --prefix /opt/x")
    check(c is not None and c.line == 4 and c.skip_reason == "installs into /opt",
          "an inline command over two lines starts on its first line and carries its marker")
    c = by_text.get("build/bin/finger_sim --out a.csv")
    check(c is not None and c.line == 9 and c.expects == [(10, "max, whole run 0.0624 0.1884 0.2375")],
          "a block command and its # expect: line")
    c = by_text.get("valgrind --tool=callgrind build/bin/finger_sim")
    check(c is not None and c.skip_reason == "valgrind run",
          "a measuring tool's line in an indented block is a command, with its marker")
    loop = [x for x in cmds if x.text.startswith("for ")]
    check(len(loop) == 1 and loop[0].line == 11 and loop[0].skip_reason == "long, 1 min",
          "a for loop over four lines is one command, marked on its last line")


def test_expect_lacking_command():
    try:
        dc.extract("p.md", "```sh\n# expect: 1\n```\n")
        check(False, "an # expect: line before any command is refused")
    except ValueError as e:
        check("p.md:2" in str(e), f"the refusal names the doc and line: {e}")


def test_matching():
    out = ("tracking error [deg]              MCP        PIP        DIP\n"
           "  max, whole run               0.0624     0.1884     0.2375\n"
           "solver: 23945 steps (24.9 per sample, at most 40), 2 root events\n"
           "ok,0.06239895145783127,0.18838059978498903\n"
           "| smc-model | 1000 | 0 (0.0 %) | 0 | 8e+03 / 115 |\n")
    good = ["max, whole run 0.0624 0.1884 0.2375", "max whole run 0.062 0.188 0.24", "24.9 per sample",
            "2 root events", "0.0623989515 0.1883805998", "| smc-model | 1000 | 0 (0.0 %) | 0 | 8e+03 / 115 |",
            "0.06 / 0.19", "solver: ... 24.9 per sample ... 2 root", "max ... 0.2375"]
    bad = ["max, whole run 0.0625 0.1884 0.2375", "max, whole run 0.1884", "0.0624 0.2375",
           "24.8 per sample", "3 root events", "0.0623989516", "| smc | 1000 |", "0.0624 0.1884 0.2375 0.1",
           "9e+03 / 115", "", "...", "0.2375 ... max", "solver: ... 3 root events"]
    for e in good:
        check(dc.expect_found(e, out), f"'{e}' is found")
    for e in bad:
        check(not dc.expect_found(e, out), f"'{e}' is not found")


def main():
    test_extraction()
    test_expect_lacking_command()
    test_matching()
    for f in FAILURES:
        print(f"FAIL {f}")
    print(f"docs_extractor: {len(FAILURES)} failed")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
