# SPDX-License-Identifier: BSD-3-Clause
"""run_scenario: finger_sim's run from Python, and its Trace."""

from __future__ import annotations

import os
from typing import Any, Dict, Iterator, Tuple

import numpy as np

from . import _core, _options
from ._paths import shipped_reference

#: finger_sim's settings that make no sense for a call: where the file and
#: the summary go (Trace.to_csv writes the file), the config file, and
#: keeping a failed run's partial file (a failed run raises SimulationError).
EXCLUDED = ("out", "quiet", "config", "keep-partial")

COLUMNS: Tuple[str, ...] = tuple(_core.TRACE_HEADER.split(","))


class Trace:
    """The trace of one run: finger_sim's CSV columns as float64 arrays
    (``trace["theta_1"]``, ``trace.columns``, ``len(trace)`` rows, one per
    control sample), the summary figures and the solver's counters.

    ``summary`` (a dict, also readable as attributes: ``trace.max_error_deg``)
    holds the tracking errors e = theta_ref - theta in degrees per joint
    (MCP, PIP, DIP) over the whole run and from the fault on
    (``fault_from_s``), the peak tendon forces [N], the controller's faulted
    and clipped samples, the simulated and wall time [s] and the reference's
    path, sample count and fit residual [rad]. ``solver`` holds the
    integrator's counters (steps, rhs_evals, error_test_failures, ...).
    The arrays are read-only: ``to_csv`` writes the run as it was computed.
    """

    def __init__(self, raw: Dict[str, Any], options: Dict[str, Any]) -> None:
        rows = raw["rows"]
        rows.flags.writeable = False
        self._rows = rows
        self.summary: Dict[str, Any] = raw["summary"]
        self.solver: Dict[str, int] = raw["solver"]
        self.options: Dict[str, Any] = dict(options)
        for value in self.summary.values():
            if isinstance(value, np.ndarray):
                value.flags.writeable = False

    @property
    def columns(self) -> Tuple[str, ...]:
        """The column names, as finger_sim's CSV header."""
        return COLUMNS

    @property
    def rows(self) -> np.ndarray:
        """All columns as one (len, 28) float64 array (read-only)."""
        return self._rows

    def __len__(self) -> int:
        """The number of rows, one per control sample (N + 1)."""
        return int(self._rows.shape[0])

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self._rows[:, COLUMNS.index(name)]
        except ValueError:
            raise KeyError(f"{name!r}: not a trace column (columns: {', '.join(COLUMNS)})") from None

    def __contains__(self, name: object) -> bool:
        return name in COLUMNS

    def __iter__(self) -> Iterator[str]:
        return iter(COLUMNS)

    def keys(self) -> Tuple[str, ...]:
        """The column names (as ``columns``), so that ``dict(trace)`` works."""
        return COLUMNS

    def __getattr__(self, name: str) -> Any:
        summary = self.__dict__.get("summary", {})
        if name in summary:
            return summary[name]
        raise AttributeError(f"'Trace' object has no attribute {name!r}")

    def __repr__(self) -> str:
        err = ", ".join(f"{e:.4g}" for e in self.summary["max_error_deg"])
        return f"<Trace: {len(self)} rows, max tracking error [{err}] deg>"

    def to_csv(self, path: "str | os.PathLike[str]") -> None:
        """Writes finger_sim's trace file: the same bytes as
        ``finger_sim --out PATH`` with the same options (its TraceWriter;
        a temporary file renamed when complete). OSError when it cannot."""
        _core.write_trace(os.fspath(path), self._rows)

    def to_pandas(self) -> Any:
        """The trace as a pandas DataFrame (the columns, float64). Needs
        pandas: ``pip install "fingersmc[pandas]"``."""
        try:
            import pandas as pd
        except ImportError as e:
            raise ImportError('Trace.to_pandas needs pandas: pip install "fingersmc[pandas]"') from e
        return pd.DataFrame(np.array(self._rows), columns=list(COLUMNS))


def run_scenario(**options: Any) -> Trace:
    args = _options.command_line("run_scenario", _core.sim_option_infos(), EXCLUDED, options)
    if options.get("reference") is None:
        shipped = shipped_reference()
        if shipped is not None:
            args.append("--reference=" + shipped)
    return Trace(_core.run_scenario_args(args), options)


run_scenario.__doc__ = (
    """Runs finger_sim's scenario (the paper scenario, spec 7, or a variant)
and returns its Trace; the GIL is released during the run.

Every keyword is a finger_sim option, the long flag with '-' -> '_'
(``fault_mu=2e-3`` for ``--fault-mu 2e-3``), with finger_sim's default when
left out or None; joint lists are a number, a sequence or an array; a
switch (``no_fault``) is True or False. Values are parsed by finger_sim's
own option table, so a bad value raises ValueError with finger_sim's
one-line message, which names the flag (``--dt: must be positive (got -1)``);
a malformed reference CSV names file:line:field. An unknown keyword raises
TypeError. A run whose integrator fails or that diverges raises
fingersmc.SimulationError (a RuntimeError) with finger_sim's reason. The
default reference is the index_finger_closing.csv shipped in the package.
Not taken: """
    + ", ".join(_options.keyword(k) for k in EXCLUDED)
    + """ (Trace.to_csv writes the file; a failed
run raises) and the processor-in-the-loop options.

Options (from finger_sim's option table):
"""
    + _options.option_docs(_core.sim_option_infos(), EXCLUDED)
)
