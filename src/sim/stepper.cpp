// SPDX-License-Identifier: BSD-3-Clause
// The one choice of stepper for the plant's options.
#include "stepper.hpp"

#include <stdexcept>
#include <string>

namespace fingersmc::sim::detail {

void checkCall(int flag, const char* call) {
  if (flag < 0) throw StepperCallError{call, flag};
}

std::unique_ptr<Stepper> makeStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  // Every enumerator, no default: -Wswitch flags an integrator added to
  // the enum but not here.
  switch (o.integrator) {
    case Integrator::cvode:
      return makeCvodeStepper(o, dynamics);
    case Integrator::erk:  // fixed steps or adaptive, by o.erk_fixed_steps_per_sample
      return makeOwnErkStepper(o, dynamics);
    case Integrator::etd:
      return makeEtdStepper(o, dynamics);
  }
  throw std::invalid_argument("fingersmc::sim::Plant: unknown integrator " +
                              std::to_string(static_cast<int>(o.integrator)));
}

}  // namespace fingersmc::sim::detail
