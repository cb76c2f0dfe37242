// SPDX-License-Identifier: BSD-3-Clause
// The closed loop of the processor-in-the-loop driver: runScenario with an
// external controller (measure, reference at t_k = k dt, controller step,
// plant advance), the controller behind a hook, so that the firmware and
// a host controller run the same loop as finger_sim (the firmware side of
// it is fingersmc/pil/scenario_link.hpp, which finger_sim --pil uses).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "fingersmc/sim/scenario.hpp"

namespace fingersmc::pil::test {

/// What a controller returns for one sample.
struct StepOutput {
  JointVector<double> u = JointVector<double>::Zero();
  TendonForces<double> forces{};
  JointVector<double> sigma = JointVector<double>::Zero();
  JointVector<double> u_eq_hat = JointVector<double>::Zero();
  bool fault = false;            ///< the step rejected the measurement
  bool clipped = false;          ///< a torque or force limit was active
  std::uint32_t step_ticks = 0;  ///< firmware only: the step's SysTick count
};

/// Sample k's controller: `seen` is the measurement, `ref` the reference
/// at t_k; it resets itself at k == 0 with seen.theta (as runScenario).
using ControllerHook =
    std::function<StepOutput(long k, const JointState<double>& seen, const ReferenceSample<double>& ref)>;

struct LoopRow {
  JointState<double> x;  ///< true plant state at t_k
  StepOutput out;
};

/// Runs the scenario (runScenario with `controller` outside) and returns
/// one row per sample: the true state at t_k and the controller's output.
std::vector<LoopRow> runClosedLoop(const sim::ScenarioOptions& o, const ControllerHook& controller);

}  // namespace fingersmc::pil::test
