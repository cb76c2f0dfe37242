// SPDX-License-Identifier: BSD-3-Clause
// The stick-slip phase rules of spec 3 and the events each phase watches
// (the right-hand side and the root functions are inline in the header).
#include "plant_dynamics.hpp"

#include <cmath>

namespace fingersmc::sim::detail {

PlantDynamics::PlantDynamics(const PlantOptions& o)
    : model(o.params), fault(o.fault), n(kStates + (o.energy_accounting ? kEnergyStates : 0)) {}

void PlantDynamics::classify(double time, const JointState<double>& x, const JointVector<double>& input,
                             PipPhase& ph, double& sign) const noexcept {
  if (!faultOnAt(time)) {
    ph = PipPhase::no_fault;
    return;
  }
  switch (fault.model) {
    case FrictionModel::tanh:
      ph = PipPhase::sliding;  // the regularized friction never sticks
      return;
    case FrictionModel::exact:
      break;
  }
  const double mu = fault.mu_Nm;
  if (ph != PipPhase::stuck && x.omega(1) != 0.0) {
    ph = PipPhase::sliding;
    sign = x.omega(1) > 0.0 ? 1.0 : -1.0;
    return;
  }
  const double f = holdingTorque(x.theta, x.omega, input);
  if (std::abs(f) <= mu) {
    ph = PipPhase::stuck;
  } else {
    ph = PipPhase::sliding;
    sign = f > 0.0 ? -1.0 : 1.0;  // the joint starts moving towards -f
  }
}

RootSetup PlantDynamics::rootSetup() const noexcept {
  RootSetup r;
  switch (fault.model) {
    case FrictionModel::tanh:
      return r;  // smooth: no events
    case FrictionModel::exact:
      break;
  }
  if (phase == PipPhase::no_fault) return r;
  r.count = kRoots;
  if (phase == PipPhase::sliding) {
    r.direction[0] = slide_sign > 0.0 ? -1 : 1;  // th2' falling to 0 from its sign
  } else {
    r.direction[0] = -1;  // mu - f falls through 0: f exceeds +mu
    r.direction[1] = -1;  // mu + f falls through 0: f falls below -mu
  }
  return r;
}

}  // namespace fingersmc::sim::detail
