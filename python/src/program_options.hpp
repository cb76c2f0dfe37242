// SPDX-License-Identifier: BSD-3-Clause
// What run_scenario and sweep share: a program's option table as Python
// dicts (for the generated docstrings and the keyword check), the
// command line of keyword options, and the programs' errors as Python
// exceptions with the programs' one-line messages.
#pragma once

#include <nanobind/nanobind.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "atomic_output.hpp"
#include "fingersmc/io/input_error.hpp"
#include "option_info.hpp"
#include "usage_error.hpp"

namespace fingersmc::py {

namespace nb = nanobind;

/// Every row's info as a dict: key, metavar, group, summary, unit, domain,
/// detail, default, note, switch, choices, controllers, integrators.
nb::list optionInfoList(const std::vector<cli::OptionInfo>& infos);

/// argv for a program's parseCommandLine: the program's name, then the
/// arguments (each "--key=value" or "--key", built by fingersmc/_options.py).
class Argv {
 public:
  Argv(const char* program, const std::vector<std::string>& args);
  int argc() const noexcept { return static_cast<int>(pointers_.size()); }
  const char* const* argv() const noexcept { return pointers_.data(); }

 private:
  std::vector<std::string> text_;
  std::vector<const char*> pointers_;
};

/// A file that cannot be written: OSError in Python (registered by
/// bindSimulationError).
class OsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Registers fingersmc.SimulationError (a RuntimeError) for
/// sim::SimulationError and its subclasses.
void bindSimulationError(nb::module_& m);

/// Runs f (which may release the GIL) and rethrows the programs' errors as
/// Python exceptions: bad input (UsageError, io::InputError,
/// std::invalid_argument) as ValueError, a file that cannot be written as
/// OSError, each with the program's one-line message; SimulationError
/// passes on (bindSimulationError translates it).
template <class F>
auto translated(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const cli::OutputPathError& e) {
    throw OsError(e.what());
  } catch (const cli::OutputWriteError& e) {
    throw OsError(e.what());
  } catch (const cli::UsageError& e) {
    throw nb::value_error(e.what());
  } catch (const io::InputError& e) {
    throw nb::value_error(e.what());
  } catch (const std::invalid_argument& e) {
    throw nb::value_error(e.what());
  }
}

}  // namespace fingersmc::py
