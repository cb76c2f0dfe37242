// SPDX-License-Identifier: BSD-3-Clause
#include "pil_closed_loop.hpp"

#include <stdexcept>
#include <string>
#include <variant>

#include "fingersmc/kinematics.hpp"
#include "fingersmc/sim/measurement.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/tendons.hpp"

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
  const ValidationReport r = sim::ScenarioOptions::validate(o);
  if (!r.ok()) throw std::invalid_argument("invalid scenario: " + sim::describe(r));
  const long n_samples = sim::sampleCount(o);
  sim::Plant plant(o.plant);
  const Model<double> plant_model(o.plant.params);
  sim::Sensor sensor(o.measurement);
  JointState<double> x0 = o.initial_state;
  if (o.start_on_reference) {
    x0.theta = o.reference.evaluate(0.0).theta;
    x0.omega.setZero();
  }
  plant.reset(x0, 0.0);

  std::vector<LoopRow> rows;
  rows.reserve(static_cast<std::size_t>(n_samples) + 1u);
  for (long k = 0; k <= n_samples; ++k) {
    const double t_k = static_cast<double>(k) * o.dt_s;
    const JointState<double>& x = plant.state();
    const JointState<double> seen = sensor.measure(x);
    const ReferenceSample<double> ref = o.reference.evaluate(t_k);
    LoopRow row;
    row.x = x;
    row.out = controller(k, seen, ref);
    const JointVector<double> input =
        o.drive_through_tendons ? tendonMap(plant_model, Trig<double>(x.theta)).jointTorques(row.out.forces)
                                : row.out.u;
    rows.push_back(row);
    if (k < n_samples) plant.advance(static_cast<double>(k + 1) * o.dt_s, input);
  }
  return rows;
}

}  // namespace fingersmc::pil::test
