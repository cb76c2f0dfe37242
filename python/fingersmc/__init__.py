# SPDX-License-Identifier: BSD-3-Clause
"""fingersmc from Python: the finger model, tendon statics, controllers and
reference trajectory of the C++ core (fingersmc._core, built with nanobind),
and finger_sim's and finger_sweep's runs (run_scenario, sweep: the programs'
options, defaults, messages and files, on threads or a Dask cluster).

SI units throughout; names follow the C++ ones in snake_case
(``massMatrix`` -> ``Model.mass_matrix``) and every option keeps its C++
field name (``lambda_per_s``, ``kp_Nm_per_rad``). float64 classes have
float32 twins with the suffix ``F32`` (``ModelF32``, ``SmcF32``), which
compute as firmware does. See docs/python.md.
"""

from __future__ import annotations

from typing import Any

from . import _core
from ._core import (
    CONTROLLERS,
    CONTROLLERS_F32,
    Model,
    ModelF32,
    Params,
    PolynomialReference,
    PolynomialReferenceF32,
    ReferenceData,
    ReferenceFit,
    ReferenceSample,
    ReferenceSampleF32,
    fit_reference,
    parse_reference_csv,
    SimulationError,
    read_reference_csv,
)
from ._scenario import Trace, run_scenario
from ._sweep import SweepResult, sweep

# The controller classes (Smc, SmcModel, Ctc, Pid, ... and their F32 twins)
# come from the C++ registry, so that a controller added there is exported
# here without a change.
for _registry in (CONTROLLERS, CONTROLLERS_F32):
    for _cls in _registry.values():
        globals()[_cls.__name__] = _cls
del _registry, _cls

__version__: str
try:
    from importlib.metadata import version as _version

    __version__ = _version("fingersmc")
except Exception:  # an uninstalled build tree
    __version__ = "unknown"


def controller(name: str, dtype: Any = "float64", **options: Any) -> Any:
    """A controller by its finger_sim name ("smc", "smc-model", "ctc", "pid").

    ``dtype`` is "float64" (default) or "float32" (the firmware's scalar
    type); ``options`` are the controller's keyword options (C++ field
    names, SI units: see the class's docstring). Raises ValueError for an
    unknown name or dtype and for options that do not validate.
    """
    kind = str(getattr(dtype, "__name__", dtype))
    registries = {"float64": CONTROLLERS, "float32": CONTROLLERS_F32}
    if kind not in registries:
        raise ValueError(f"dtype: must be float64 or float32 (got {dtype!r})")
    registry = registries[kind]
    if name not in registry:
        raise ValueError(f"controller: unknown name {name!r} (known: {', '.join(registry)})")
    return registry[name](**options)


__all__ = [
    "CONTROLLERS",
    "CONTROLLERS_F32",
    "Model",
    "ModelF32",
    "Params",
    "PolynomialReference",
    "PolynomialReferenceF32",
    "ReferenceData",
    "ReferenceFit",
    "ReferenceSample",
    "ReferenceSampleF32",
    "SimulationError",
    "SweepResult",
    "Trace",
    "controller",
    "fit_reference",
    "parse_reference_csv",
    "read_reference_csv",
    "run_scenario",
    "sweep",
] + [cls.__name__ for r in (CONTROLLERS, CONTROLLERS_F32) for cls in r.values()]
