# SPDX-License-Identifier: BSD-3-Clause
"""Files the package ships: the paper's reference data."""

from __future__ import annotations

import pathlib
from typing import Optional

_DATA = pathlib.Path(__file__).resolve().parent / "data"


def shipped_reference() -> Optional[str]:
    """The shipped index_finger_closing.csv inside the installed package
    (None in a source tree without it: the programs' own default applies)."""
    path = _DATA / "index_finger_closing.csv"
    return str(path) if path.is_file() else None
