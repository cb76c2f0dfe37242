// SPDX-License-Identifier: BSD-3-Clause
#include "pil_closed_loop.hpp"

#include <stdexcept>
#include <string>
#include <variant>

namespace fingersmc::pil::test {

SlidingModeController<float>::Options effectiveSmcOptions(const sim::ScenarioOptions& o) {
  const auto* own = std::get_if<SlidingModeController<double>::Options>(&o.controller);
  if (own == nullptr)
    throw std::invalid_argument(std::string("the firmware runs the paper's SMC, the scenario names ") +
                                sim::controllerName(o.controller));
  // As scenario.cpp's effectiveOptions(): dt, allocation and model of the scenario.
  SlidingModeController<double>::Options d = *own;
  d.dt_s = o.dt_s;
  d.allocation = o.allocation;
  d.model = o.controller_model_from_plant ? o.plant.params : own->model;
  d.model.mass_kg *= o.model_scale;
  d.model.inertia_kgm2 *= o.model_scale;
  return castControllerOptions<float, SlidingModeController<double>>(d);
}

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
