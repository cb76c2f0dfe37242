// SPDX-License-Identifier: BSD-3-Clause
#include "program_options.hpp"

#include <nanobind/stl/string.h>

#include "fingersmc/sim/simulation_error.hpp"

namespace fingersmc::py {

namespace {

nb::list strings(const std::vector<std::string>& v) {
  nb::list out;
  for (const std::string& s : v) out.append(nb::str(s.c_str()));
  return out;
}

}  // namespace

nb::list optionInfoList(const std::vector<cli::OptionInfo>& infos) {
  nb::list out;
  for (const cli::OptionInfo& o : infos) {
    nb::dict d;
    d["key"] = o.key;
    d["metavar"] = o.metavar;
    d["group"] = std::string(cli::groupTitle(o.group));
    d["summary"] = o.summary;
    d["unit"] = o.unit;
    d["domain"] = o.domain;
    d["detail"] = o.detail;
    d["default"] = o.default_text;
    d["note"] = o.default_note;
    d["switch"] = o.isSwitch();
    d["is_path"] = o.is_path;
    d["choices"] = strings(o.choices);
    d["controllers"] = strings(o.controllers);
    d["integrators"] = strings(o.integrators);
    out.append(d);
  }
  return out;
}

Argv::Argv(const char* program, const std::vector<std::string>& args) : text_(args) {
  pointers_.push_back(program);
  for (const std::string& s : text_) pointers_.push_back(s.c_str());
}

void bindSimulationError(nb::module_& m) {
  nb::exception<sim::SimulationError> error(m, "SimulationError", PyExc_RuntimeError);
  error.attr("__doc__") =
      "A run that failed: the integrator gave up (its flag, the time and the state) or the state left "
      "the divergence bounds; the message is finger_sim's reason (it prints 'simulation failed: ' "
      "before it).";
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const OsError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    }
  });
}

}  // namespace fingersmc::py
