// SPDX-License-Identifier: BSD-3-Clause
#include "pil_closed_loop.hpp"

namespace fingersmc::pil::test {

std::vector<LoopRow> runClosedLoop(const sim::ScenarioOptions& o, const ControllerHook& controller) {
  // runScenario's own loop (plant, sensor, tendons, divergence bounds),
  // with u_k from outside; the hook's outputs and the true states are
  // collected side by side, one per sample.
  std::vector<LoopRow> rows;
  rows.reserve(static_cast<std::size_t>(sim::sampleCount(o)) + 1u);
  const sim::ExternalController external = [&](long k, const JointState<double>& seen,
                                               const ReferenceSample<double>& ref) {
    LoopRow row;
    row.out = controller(k, seen, ref);
    rows.push_back(row);
    sim::ExternalStep step;
    step.u = row.out.u;
    step.sigma = row.out.sigma;
    step.u_eq_hat = row.out.u_eq_hat;
    step.forces = row.out.forces;
    step.fault = row.out.fault;
    step.clipped = row.out.clipped;
    return step;
  };
  std::size_t seen_rows = 0;
  sim::runScenario(
      o,
      [&](const sim::TraceRow& r) {
        rows[seen_rows].x.theta = r.theta;
        rows[seen_rows].x.omega = r.omega;
        ++seen_rows;
      },
      external);
  rows.resize(seen_rows);
  return rows;
}

}  // namespace fingersmc::pil::test
