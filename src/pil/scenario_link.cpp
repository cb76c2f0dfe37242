// SPDX-License-Identifier: BSD-3-Clause
#include "fingersmc/pil/scenario_link.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace fingersmc::pil {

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

PilIdentity configureFirmware(PilController& controller, const sim::ScenarioOptions& o,
                              PilInterface interface) {
  const PilIdentity id = controller.handshake(effectiveSmcOptions(o), interface);
  controller.loadReference(o.reference, o.dt_s);
  return id;
}

sim::ExternalStep externalStepOf(const PilCommand& c) {
  sim::ExternalStep s;
  s.u = c.u_Nm.cast<double>();
  s.forces.flexor = c.forces.flexor.cast<double>();
  s.forces.extensor = c.forces.extensor.cast<double>();
  s.sigma = c.sigma_rad_s.cast<double>();
  s.u_eq_hat = c.u_eq_hat_Nm.cast<double>();
  s.fault = c.fault;
  s.clipped = c.status == Status::clipped || c.allocation_status == Status::clipped;
  return s;
}

sim::ExternalController firmwareController(PilController& controller, CommandObserver observe) {
  return [&controller, observe = std::move(observe)](long k, const JointState<double>& measured,
                                                     const ReferenceSample<double>&) {
    if (k == 0) controller.reset(measured.theta.cast<float>());
    const PilCommand c = controller.step(k, measured.cast<float>());
    if (observe) observe(k, c);
    return externalStepOf(c);
  };
}

}  // namespace fingersmc::pil
