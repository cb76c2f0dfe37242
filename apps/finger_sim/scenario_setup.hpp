// SPDX-License-Identifier: BSD-3-Clause
// From finger_sim's options to the library's scenario, and from the
// runner's rows to the trace's columns: the one place both are done, so
// that every front end on finger_sim's options (the program, the Python
// package) runs the same scenario and writes the same bytes.
#pragma once

#include "cli_options.hpp"
#include "fingersmc/reference.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "fingersmc/status.hpp"
#include "trace_writer.hpp"

namespace finger_sim {

/// The paper scenario (spec 7) with the options' settings applied. Not yet
/// validated: see checkScenario.
fingersmc::sim::ScenarioOptions scenarioOf(const CliOptions& c,
                                           const fingersmc::PolynomialReference<double>& reference);

/// Validates the scenario; throws UsageError with the first issue as one
/// line naming its flag.
void checkScenario(const fingersmc::sim::ScenarioOptions& options);

/// The trace's columns of one runner row, in kTraceHeader's order.
TraceRow traceRowOf(const fingersmc::sim::TraceRow& r);

/// Where the tracking errors start being scored "after the fault": its
/// switch-on time, or infinity when the run has no fault.
double faultFromSeconds(const CliOptions& c);

}  // namespace finger_sim
