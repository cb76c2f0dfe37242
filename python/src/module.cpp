// SPDX-License-Identifier: BSD-3-Clause
// The extension module fingersmc._core: the header-only core (model,
// tendons, controllers), the reference reader and fit. The package
// fingersmc re-exports it (python/fingersmc/__init__.py).
#include "bindings.hpp"

NB_MODULE(_core, m) {
  m.doc() =
      "fingersmc's C++ core: the finger model, tendon statics, controllers and reference "
      "trajectory (SI units throughout; see docs/python.md).";
  fingersmc::py::bindParams(m);
  fingersmc::py::bindModel(m);
  fingersmc::py::bindControllers(m);
  fingersmc::py::bindReference(m);
  fingersmc::py::bindScenario(m);
  fingersmc::py::bindSweep(m);
}
