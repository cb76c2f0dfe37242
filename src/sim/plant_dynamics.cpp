// SPDX-License-Identifier: BSD-3-Clause
// The finger's right-hand side and stick-slip event functions (spec 3,
// paper eqs. (1) and (17)) on the steppers' flat state array.
#include "plant_dynamics.hpp"

#include <cmath>

namespace fingersmc::sim::detail {

PlantDynamics::PlantDynamics(const PlantOptions& o)
    : model(o.params), fault(o.fault), n(kStates + (o.energy_accounting ? kEnergyStates : 0)) {}

double PlantDynamics::holdingTorque(const JointVector<double>& theta, const JointVector<double>& omega,
                                    const JointVector<double>& input) const noexcept {
  JointVector<double> w = omega;
  w(1) = 0.0;
  const Trig<double> tr(theta);
  const JointVector<double> h = input - coriolisVector(model, tr, w) - gravityVector(model, tr);
  const Ldlt3<double> L(massMatrix(model, tr));
  const JointVector<double> a = L.solve(h);
  const JointVector<double> minv_col = L.solve(JointVector<double>::Unit(1));
  return -a(1) / minv_col(1);
}

double PlantDynamics::faultTorqueIn(PipPhase ph, double sign, const JointVector<double>& theta,
                                    const JointVector<double>& omega,
                                    const JointVector<double>& input) const noexcept {
  switch (ph) {
    case PipPhase::no_fault:
      return 0.0;
    case PipPhase::stuck:
      return holdingTorque(theta, omega, input);
    case PipPhase::sliding:
      switch (fault.model) {
        case FrictionModel::tanh:
          return -fault.mu_Nm * std::tanh(omega(1) / fault.tanh_rate_scale_rad_s);
        case FrictionModel::exact:
          return -fault.mu_Nm * sign;
      }
  }
  return 0.0;
}

void PlantDynamics::classify(double time, const JointState<double>& x, const JointVector<double>& input,
                             PipPhase& ph, double& sign) const noexcept {
  if (!faultOnAt(time)) {
    ph = PipPhase::no_fault;
    return;
  }
  if (fault.model == FrictionModel::tanh) {
    ph = PipPhase::sliding;  // the regularized friction never sticks
    return;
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
  if (phase == PipPhase::no_fault || fault.model != FrictionModel::exact) return r;
  r.count = kRoots;
  if (phase == PipPhase::sliding) {
    r.direction[0] = slide_sign > 0.0 ? -1 : 1;  // th2' falling to 0 from its sign
  } else {
    r.direction[0] = -1;  // mu - f falls through 0: f exceeds +mu
    r.direction[1] = -1;  // mu + f falls through 0: f falls below -mu
  }
  return r;
}

int PlantDynamics::rhs(const double* y, double* dd) const noexcept {
  const JointVector<double> theta(y[0], y[1], y[2]);
  JointVector<double> omega(y[3], y[4], y[5]);
  const bool stuck = phase == PipPhase::stuck;
  if (stuck) omega(1) = 0.0;
  const Trig<double> tr(theta);
  const JointVector<double> h =
      u - coriolisVector(model, tr, omega) - gravityVector(model, tr);  // paper eq. (1)
  const Ldlt3<double> L(massMatrix(model, tr));
  JointVector<double> acc;
  double tau2 = 0.0;
  if (stuck) {
    // Constrained: th2'' = 0 with the holding torque f (spec 3).
    const JointVector<double> a = L.solve(h);
    const JointVector<double> col = L.solve(JointVector<double>::Unit(1));
    tau2 = -a(1) / col(1);
    acc = a + tau2 * col;
    acc(1) = 0.0;
  } else {
    tau2 = faultTorqueIn(phase, slide_sign, theta, omega, u);
    JointVector<double> rhs_h = h;
    rhs_h(1) += tau2;
    acc = L.solve(rhs_h);
  }
  dd[0] = omega(0);
  dd[1] = omega(1);
  dd[2] = omega(2);
  dd[3] = acc(0);
  dd[4] = acc(1);
  dd[5] = acc(2);
  if (n > kStates) {
    dd[6] = u.dot(omega);                                               // input power
    dd[7] = omega.dot(model.params().viscous_Nms.cwiseProduct(omega));  // viscous loss
    dd[8] = tau2 * omega(1);                                            // fault power
  }
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(dd[i])) return 1;
  }
  return 0;
}

void PlantDynamics::roots(const double* y, double* g) const noexcept {
  if (phase == PipPhase::stuck) {
    const JointVector<double> theta(y[0], y[1], y[2]);
    const JointVector<double> omega(y[3], 0.0, y[5]);
    const double f = holdingTorque(theta, omega, u);
    g[0] = fault.mu_Nm - f;
    g[1] = fault.mu_Nm + f;
  } else {
    g[0] = y[4];
    g[1] = 1.0;
  }
}

}  // namespace fingersmc::sim::detail
