// SPDX-License-Identifier: BSD-3-Clause
// The parts of the extension module fingersmc._core, one function each.
#pragma once

#include <nanobind/nanobind.h>

namespace fingersmc::py {

namespace nb = nanobind;
using namespace nb::literals;

void bindParams(nb::module_& m);
void bindModel(nb::module_& m);
void bindControllers(nb::module_& m);
void bindReference(nb::module_& m);
void bindScenario(nb::module_& m);
void bindSweep(nb::module_& m);

}  // namespace fingersmc::py
