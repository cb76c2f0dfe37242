# SPDX-License-Identifier: BSD-3-Clause
"""Keyword options -> a program's command line, checked against its option
table (fingersmc._core.sim_option_infos / sweep_option_infos), and the
docstrings generated from the same table.

A keyword is the long flag with '-' -> '_' (``fault_mu`` for ``--fault-mu``).
Each value becomes the text of ``--key=value`` and is parsed by the
program's own parser, so a bad value raises ValueError with the program's
one-line message, which names the flag (``--dt: must be positive (got -1)``).
"""

from __future__ import annotations

import numbers
import os
from typing import Any, Dict, Iterable, List, Sequence

import numpy as np


def keyword(key: str) -> str:
    """The keyword of a flag: "fault-mu" -> "fault_mu"."""
    return key.replace("-", "_")


def usable(infos: Iterable[dict], excluded: Sequence[str]) -> List[dict]:
    """The rows a Python call takes: all but the excluded keys and the
    processor-in-the-loop ones (pil*), which need a target, not a value."""
    return [i for i in infos if i["key"] not in excluded and not i["key"].startswith("pil")]


def value_text(flag: str, value: Any) -> str:
    """The command-line text of a value: numbers in shortest round-trip
    form (repr of the double), sequences and arrays comma-separated."""
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, (list, tuple, np.ndarray)):
        items = np.asarray(value).ravel().tolist() if isinstance(value, np.ndarray) else list(value)
        return ",".join(value_text(flag, v) for v in items)
    raise TypeError(f"{flag}: expected a number, a string or a sequence of numbers (got {type(value).__name__})")


def command_line(
    function: str, infos: Sequence[dict], excluded: Sequence[str], options: Dict[str, Any]
) -> List[str]:
    """The arguments of the keyword options (None: the default). Raises
    TypeError for a keyword the program does not take."""
    rows = {keyword(i["key"]): i for i in usable(infos, excluded)}
    args: List[str] = []
    for name, value in options.items():
        info = rows.get(name)
        if info is None:
            if name.replace("_", "-") in excluded or name.startswith("pil"):
                raise TypeError(f"{function}() does not take {name!r} (a command-line setting only)")
            raise TypeError(f"{function}() got an unexpected keyword argument {name!r}")
        if value is None:
            continue
        flag = "--" + info["key"]
        if info["switch"]:
            if not isinstance(value, (bool, np.bool_)):
                raise ValueError(f"{flag}: expected True or False (got {value!r})")
            if value:
                args.append(flag)
            continue
        args.append(f"{flag}={value_text(flag, value)}")
    return args


def describe(info: dict) -> str:
    """One option as a docstring entry: name, what it sets, unit, domain,
    default."""
    name = keyword(info["key"])
    what = info["summary"] or ""
    applies = info["controllers"] or info["integrators"]
    if applies:
        what = " and ".join(applies) + " only: " + what
    text = f"{name}"
    if info["switch"]:
        text += " (bool)"
    elif info["metavar"]:
        text += f" ({info['metavar']})"
    text += f": {what}"
    if info["unit"]:
        text += f" [{info['unit']}]"
    if info["domain"]:
        text += f", {info['domain']}"
    text += info["detail"] or ""
    default = info["default"]
    if info["key"] == "reference" and default:
        default = "the index_finger_closing.csv shipped in the package"
    if default:
        text += f". Default: {default}"
        if info["note"]:
            text += f" ({info['note']})"
    elif info["switch"]:
        text += ". Default: False"
    return text + "."


def option_docs(infos: Sequence[dict], excluded: Sequence[str]) -> str:
    """Every usable option, grouped as the program's --help groups them."""
    lines: List[str] = []
    group = None
    for info in usable(infos, excluded):
        if info["group"] != group:
            group = info["group"]
            lines.append(f"\n{group.capitalize()}:")
        lines.append("    " + describe(info))
    return "\n".join(lines)
