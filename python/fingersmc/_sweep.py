# SPDX-License-Identifier: BSD-3-Clause
"""sweep: finger_sweep's Monte Carlo sweep from Python, on C++ threads or on
a Dask cluster, with finger_sweep's rows to the byte."""

from __future__ import annotations

import math
import os
import tempfile
import uuid
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from . import _core, _options
from ._paths import shipped_reference

#: finger_sweep's settings that make no sense for a call: the file and the
#: summary (out= and SweepResult.to_csv write the file), the config file,
#: the journal (--resume) and the slices (--shard: a cluster splits runs).
EXCLUDED = ("out", "quiet", "config", "resume", "shard")

HEADER: Tuple[str, ...] = tuple(_core.SWEEP_HEADER.split(","))


def _column(texts: Sequence[str]) -> np.ndarray:
    """A column's values as int64 (uint64 beyond), float64 or str."""
    try:
        ints = [int(t) for t in texts]
        dtype = np.int64 if all(-(2**63) <= v < 2**63 for v in ints) else np.uint64
        return np.array(ints, dtype=dtype)
    except ValueError:
        pass
    try:
        return np.array([float(t) for t in texts], dtype=np.float64)
    except ValueError:
        return np.array(texts, dtype=str)


class SweepResult:
    """The rows of a sweep, as finger_sweep writes them: ``result[name]``
    is the column of the CSV header ``name`` (int64 for counts and indices,
    float64 for figures, str for the controller and the status),
    ``result.columns`` the header, ``len(result)`` the runs; ``lines`` the
    rows' text."""

    def __init__(self, lines: List[str]) -> None:
        self.lines: List[str] = lines
        self._columns: Optional[Dict[str, np.ndarray]] = None

    @property
    def columns(self) -> Tuple[str, ...]:
        """The column names, as finger_sweep's CSV header."""
        return HEADER

    def __len__(self) -> int:
        return len(self.lines)

    def _parsed(self) -> Dict[str, np.ndarray]:
        if self._columns is None:
            fields = [line.split(",") for line in self.lines]
            self._columns = {
                name: _column([f[i] for f in fields]) for i, name in enumerate(HEADER)
            }
        return self._columns

    def __getitem__(self, name: str) -> np.ndarray:
        if name not in HEADER:
            raise KeyError(f"{name!r}: not a sweep column (columns: {', '.join(HEADER)})")
        return self._parsed()[name]

    def to_dict(self) -> Dict[str, np.ndarray]:
        """Every column by its header name."""
        return dict(self._parsed())

    def csv_text(self) -> str:
        """The file finger_sweep writes: the header, then one line per run."""
        return _core.SWEEP_HEADER + "\n" + "".join(line + "\n" for line in self.lines)

    def to_csv(self, path: "str | os.PathLike[str]") -> None:
        """Writes the same bytes as ``finger_sweep --out PATH`` for the same
        sweep, into a temporary file renamed when complete."""
        path = os.fspath(path)
        folder = os.path.dirname(os.path.abspath(path))
        fd, tmp = tempfile.mkstemp(prefix=".fingersmc-sweep-", dir=folder)
        try:
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as f:
                f.write(self.csv_text())
            os.replace(tmp, path)
        except BaseException:
            if os.path.exists(tmp):
                os.unlink(tmp)
            raise

    def to_pandas(self) -> Any:
        """The rows as a pandas DataFrame. Needs pandas:
        ``pip install "fingersmc[pandas]"``."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError('SweepResult.to_pandas needs pandas: pip install "fingersmc[pandas]"') from e
        return pd.DataFrame(self._parsed(), columns=list(HEADER))


def chunk_rows(args: List[str], first: int, end: int) -> Tuple[int, List[str]]:
    """A Dask task: the rows of runs [first, end) on one thread."""
    return first, _core.sweep_rows(args, first, end - first, 1)


def checked(chunks: Sequence[Tuple[int, List[str]]], first: int, count: int) -> List[str]:
    """The chunks' rows in run order; raises RuntimeError unless every run
    index of [first, first + count) is there exactly once (a lost worker's
    tasks are recomputed: this shows none went missing or came twice)."""
    rows = [row for _, part in sorted(chunks, key=lambda c: c[0]) for row in part]
    runs = [int(row.split(",", 1)[0]) for row in rows]
    if runs != list(range(first, first + count)):
        seen = set(runs)
        missing = [r for r in range(first, first + count) if r not in seen]
        twice = sorted({r for r in runs if runs.count(r) > 1})
        raise RuntimeError(
            f"sweep: the results do not hold runs {first}..{first + count - 1} once each "
            f"(missing {missing[:10]}, more than once {twice[:10]})"
        )
    return rows


def _on_dask(client: Any, args: List[str], first: int, count: int, chunk_size: Optional[int]) -> List[str]:
    if chunk_size is None:
        threads = max(1, sum(client.nthreads().values()))
        chunk_size = max(1, math.ceil(count / (4 * threads)))
    if chunk_size < 1:
        raise ValueError(f"chunk_size: must be at least 1 (got {chunk_size})")
    token = uuid.uuid4().hex
    futures = [
        client.submit(chunk_rows, args, a, min(a + chunk_size, first + count), key=f"fingersmc-sweep-{token}-{a}",
                      pure=False)
        for a in range(first, first + count, chunk_size)
    ]
    try:
        return checked(client.gather(futures), first, count)
    finally:
        for f in futures:
            f.release()


def sweep(
    runs: Optional[int] = None,
    seed: Optional[int] = None,
    first_run: Optional[int] = None,
    *,
    client: Any = None,
    chunk_size: Optional[int] = None,
    out: "str | os.PathLike[str] | None" = None,
    **options: Any,
) -> SweepResult:
    given = dict(options, runs=runs, seed=seed, first_run=first_run)
    if given.get("reference") is None:
        given["reference"] = shipped_reference()
    else:
        # Workers may run elsewhere: the path as seen from here.
        given["reference"] = os.path.abspath(os.fspath(given["reference"]))
    args = _options.command_line("sweep", _core.sweep_option_infos(), EXCLUDED, given)
    first, count, _ = _core.check_sweep(args)
    if client is None:
        lines = checked([(first, _core.sweep_rows(args, first, count))], first, count)
    else:
        lines = _on_dask(client, args, first, count, chunk_size)
    result = SweepResult(lines)
    if out is not None:
        result.to_csv(out)
    return result


sweep.__doc__ = (
    """Runs finger_sweep's Monte Carlo sweep and returns its rows (a SweepResult).

runs, seed, first_run and every other keyword are finger_sweep options,
the long flag with '-' -> '_', with finger_sweep's defaults; values are
parsed by finger_sweep's option table (ValueError with its one-line message,
naming the flag, for a bad value; TypeError for an unknown keyword). The
sweep's ranges are checked before anything runs, as finger_sweep does.

Without client the runs go over C++ threads (the threads option, default
all cores) with the GIL released. With client (a dask.distributed.Client)
the runs are split into chunks of chunk_size consecutive run indices
(default: about four chunks per worker thread), each a task computing its
rows in C++ on the worker; the rows come back in run order, checked to hold
every run exactly once (a lost worker's tasks are recomputed by the
scheduler). Each run depends only on (seed, run index), so the result is
byte-identical to ``finger_sweep --runs N --seed S`` whatever the workers
and the chunks. out= writes the file as finger_sweep would. The workers
need the fingersmc package and the reference file at the same path.
Not taken: """
    + ", ".join(_options.keyword(k) for k in EXCLUDED)
    + """.

Options (from finger_sweep's option table):
"""
    + _options.option_docs(_core.sweep_option_infos(), EXCLUDED)
)
