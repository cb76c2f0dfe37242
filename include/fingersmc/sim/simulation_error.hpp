// SPDX-License-Identifier: BSD-3-Clause
// Errors of the host-side simulator: an integrator failure (SimulationError)
// and the one-line text of a validation report (for std::invalid_argument
// messages and the CLI). Host only: uses std::string and exceptions.
#pragma once

#include <stdexcept>
#include <string>

#include "fingersmc/status.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc::sim {

/// A SUNDIALS integrator failed (or produced a non-finite state). The
/// message names the integrator, the SUNDIALS flag name (e.g.
/// "CV_TOO_MUCH_WORK"), SUNDIALS' own text when it gave one, the time and
/// the state, so a failed run never passes for a wrong trace.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& message, std::string flag_name, double time_s,
                  const JointState<double>& state)
      : std::runtime_error(message), flag_name_(std::move(flag_name)), time_s_(time_s), state_(state) {}

  /// SUNDIALS flag name, e.g. "CV_TOO_MUCH_WORK", "ARK_ERR_FAILURE", or
  /// "NON_FINITE_STATE" when the state became NaN/inf.
  const std::string& flagName() const noexcept { return flag_name_; }
  /// Time the integrator had reached when it failed [s].
  double time_s() const noexcept { return time_s_; }
  /// State at that time (the last one the plant accepted).
  const JointState<double>& state() const noexcept { return state_; }

 private:
  std::string flag_name_;
  double time_s_;
  JointState<double> state_;
};

/// One line naming every stored issue of a report:
/// "<prefix><field>[i]: <problem> (got <value>); ...". Empty for a valid report.
std::string describe(const ValidationReport& report, const std::string& prefix = "");

/// Appends the issues of `sub` to `report` with each field name prefixed
/// (e.g. "plant.params." + "mass_kg"), so that nested options that share
/// field names (the plant's and the controller's Params) stay apart. The
/// prefixed names are interned for the life of the process (host only).
void appendPrefixed(ValidationReport& report, const ValidationReport& sub, const char* prefix);

}  // namespace fingersmc::sim
