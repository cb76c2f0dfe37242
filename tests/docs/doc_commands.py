# SPDX-License-Identifier: BSD-3-Clause
"""The shell commands a Markdown page shows, and the figures tied to them.

Which text is a command (the rule run_doc_commands.py applies to README.md,
docs/*.md and data/README.md):

1. Every line of a fenced block whose info string is sh, bash, shell or
   console (in a console block, only the lines that start with "$ ", the
   prompt removed; the other lines are its output). Lines that only hold a
   comment are not commands. A block whose first line is a "#!" line is the
   text of a script file (to save, or to submit to a batch system), not
   commands to run.
2. In an indented code block (four spaces, after a blank line, not inside a
   list item), every line that starts like a command: with a program of
   the tree (see 3), a "$ " prompt (removed), or one of the tools of 3 or
   for, while, if, cd, export, env, cat, cut, cmp, diff, grep, head, tail,
   ls, mkdir, or the measuring tools valgrind, callgrind_annotate, perf,
   objdump, c++. Other lines of an indented block (formulas, output shown) are
   not commands.
3. In prose and tables, an inline code span with arguments whose first word
   is a program of the tree (build/..., scripts/..., tests/..., apps/...,
   ./...) or one of the tools cmake, ctest, bash, sh, python3,
   /usr/bin/python3, /usr/bin/time, qemu-system-arm, git. A span without
   arguments (`build/bin/finger_sweep`) names a program and is not run;
   installed names (`finger_sim --no-fault`) are not commands either: the
   docs run programs from the top folder by their path.

In a block, a command ends where the text read so far is a complete shell
command (`bash -n`): a line ending in a backslash, an open quote or an open
for/if/while continues it. A command is given by its first line.

Markers, both visible to the reader as shell comments:

- `# not run by the docs test: REASON` anywhere in a command (at the end of
  its last line for a command of several lines, inside the backticks for an
  inline one) keeps the test from running it; REASON says why ("installs
  packages", "long, about 2 min", ...). A reason that starts with "long"
  runs with run_doc_commands.py --include-long.
- `# expect: TEXT` on its own line after a command ties a figure to it: some
  line of the command's output (stdout and stderr) must hold TEXT's words
  and numbers in that order, next to each other ("..." in TEXT: any words
  in between, on the same line). Punctuation (, / : % ( )) is ignored; a word must be equal; a number of the output must equal the
  doc's number when rounded to the doc's digits (0.77 matches 0.7728, 24.9
  matches 24.9, 6.6e-10 matches 6.62e-10; 0.78 does not match 0.7728).
"""

import decimal
import re
import subprocess

FENCE_LANGS = {"sh", "bash", "shell", "console"}
SKIP_MARK = re.compile(r"#\s*not run by the docs test:\s*(.*?)\s*$", re.M)
EXPECT_MARK = re.compile(r"^\s*#\s*expect:\s*(.*?)\s*$")
INLINE_TOOLS = {"cmake", "ctest", "bash", "sh", "python3", "/usr/bin/python3", "/usr/bin/time",
                "qemu-system-arm", "git"}
INLINE_PREFIXES = ("build/", "scripts/", "tests/", "apps/", "./")
BLOCK_WORDS = {"for", "while", "if", "cd", "export", "env", "cat", "cut", "cmp", "diff", "grep", "head",
               "tail", "ls", "mkdir", "valgrind", "callgrind_annotate", "perf", "objdump", "c++"}
FENCE = re.compile(r"^\s{0,3}(`{3,}|~{3,})\s*([^\s`]*)")
LIST_ITEM = re.compile(r"^\s*(?:[-*+]|\d+[.)])\s")
SPAN = re.compile(r"(?<!`)`([^`]+)`(?!`)")
TOKEN = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?|[A-Za-z_][\w.'-]*")
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?$")


class Command:
    """One documented command: where it is, its text, its marker and figures."""

    def __init__(self, path, line, text, kind):
        self.path = path          # the doc, relative to the top folder
        self.line = line          # 1-based line of its first line
        self.text = text          # the shell text, as written
        self.kind = kind          # "block" or "inline"
        self.expects = []         # (line, TEXT) of its `# expect:` lines
        m = SKIP_MARK.search(text)
        self.skip_reason = m.group(1) if m else None

    def where(self):
        return f"{self.path}:{self.line}"

    def one_line(self, width=160):
        """The command on one line, for messages."""
        s = " ".join(SKIP_MARK.sub("", self.text).replace("\\\n", " ").split())
        return s if len(s) <= width else s[:width - 3] + "..."


def is_complete(text):
    """True when `text` is a whole shell command (bash parses it)."""
    if text.rstrip("\n").endswith("\\"):
        return False
    return subprocess.run(["bash", "-n", "-c", text], stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL).returncode == 0


def starts_command(text):
    """An indented block's line that begins a command (rule 2)."""
    words = text.split()
    return bool(words) and (words[0] in INLINE_TOOLS or words[0] in BLOCK_WORDS
                            or words[0].startswith(INLINE_PREFIXES))


def block_commands(path, lines, mode="fenced"):
    """Commands of one code block; `lines` are (line number, text) pairs.
    mode: "fenced" (every line), "console" ("$ " lines), "indented" (rule 2)."""
    commands, buf, start = [], [], None
    for n, raw in lines:
        text = raw
        if not buf and mode in ("console", "indented") and text.startswith("$ "):
            text = text[2:]
        elif not buf and mode == "console":
            continue
        elif not buf and mode == "indented" and not starts_command(text) and not EXPECT_MARK.match(text):
            continue
        m = EXPECT_MARK.match(text)
        if m and not buf:
            if not commands:
                raise ValueError(f"{path}:{n}: '# expect:' before any command")
            commands[-1].expects.append((n, m.group(1)))
            continue
        if not buf and (not text.strip() or text.lstrip().startswith("#")):
            continue
        if not buf:
            start = n
        buf.append(text)
        joined = "\n".join(buf)
        if is_complete(joined):
            commands.append(Command(path, start, joined, "block"))
            buf = []
    if buf:
        commands.append(Command(path, start, "\n".join(buf), "block"))
    return commands


def is_inline_command(span):
    words = span.split()
    if len(words) < 2:
        return False
    return words[0] in INLINE_TOOLS or words[0].startswith(INLINE_PREFIXES)


def inline_commands(path, paragraph):
    """Inline commands of one paragraph, given as (line number, text) pairs."""
    text = "\n".join(t for _, t in paragraph)
    out = []
    for m in SPAN.finditer(text):
        span = " ".join(m.group(1).split())
        if is_inline_command(span):
            line = paragraph[0][0] + text.count("\n", 0, m.start())
            out.append(Command(path, line, span, "inline"))
    return out


def extract(path, content):
    """Every command of a Markdown page, in page order."""
    lines = content.split("\n")
    commands, paragraph = [], []
    i, prev_blank, in_list = 0, True, False

    def flush():
        if paragraph:
            commands.extend(inline_commands(path, paragraph))
            paragraph.clear()

    while i < len(lines):
        line = lines[i]
        fence = FENCE.match(line)
        if fence:
            flush()
            marker, lang = fence.group(1), fence.group(2).lower()
            body, i = [], i + 1
            while i < len(lines) and not lines[i].lstrip().startswith(marker):
                body.append((i + 1, lines[i]))
                i += 1
            script = bool(body) and body[0][1].startswith("#!")
            if lang in FENCE_LANGS and not script:
                commands.extend(block_commands(path, body, "console" if lang == "console" else "fenced"))
            i, prev_blank = i + 1, False
            continue
        if prev_blank and not in_list and (line.startswith("    ") or line.startswith("\t")):
            flush()
            body = []
            while i < len(lines) and (lines[i].startswith("    ") or lines[i].startswith("\t")
                                      or not lines[i].strip()):
                body.append((i + 1, lines[i][4:] if lines[i].startswith("    ") else lines[i][1:]))
                i += 1
            commands.extend(block_commands(path, body, "indented"))
            prev_blank = True
            continue
        if not line.strip():
            flush()
            prev_blank = True
            i += 1
            continue
        # A list item lasts until a line that is not indented after a blank.
        if LIST_ITEM.match(line):
            in_list = True
        elif prev_blank and not line.startswith(" "):
            in_list = False
        paragraph.append((i + 1, line))
        prev_blank = False
        i += 1
    flush()
    return commands


def tokens(text):
    """The words and numbers of a line, punctuation dropped."""
    return TOKEN.findall(text)


def token_matches(doc, out):
    """A doc token against an output token: words equal, numbers to the doc's digits."""
    if NUMBER.match(doc) and NUMBER.match(out):
        try:
            want = decimal.Decimal(doc)
            got = decimal.Decimal(out).quantize(want, rounding=decimal.ROUND_HALF_UP)
        except decimal.InvalidOperation:
            return False
        return got == want
    return doc == out


def find_run(want, have, start):
    """First index >= start where the tokens `want` follow each other in `have`."""
    for i in range(start, len(have) - len(want) + 1):
        if all(token_matches(w, h) for w, h in zip(want, have[i:i + len(want)])):
            return i
    return None


def expect_found(expect, output):
    """True when some line of `output` holds the words and numbers of `expect`
    next to each other, or, across a "...", in that order with any in between."""
    parts = [tokens(p) for p in expect.split("...")]
    parts = [p for p in parts if p]
    if not parts:
        return False
    for line in output.splitlines():
        have, pos = tokens(line), 0
        for want in parts:
            i = find_run(want, have, pos)
            if i is None:
                break
            pos = i + len(want)
        else:
            return True
    return False
