// SPDX-License-Identifier: BSD-3-Clause
// The right-hand side and the event functions of the simulated finger
// (internal to src/sim/): paper eq. (1) with the PIP fault of paper
// eq. (17) in the phase the stick-slip rules of spec 3 give, on the flat
// state array every stepper integrates. No SUNDIALS type here: the
// steppers adapt these functions to their integrator's callbacks.
#pragma once

#include <cmath>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/sim/plant.hpp"

#if defined(__GNUC__)
#define FINGERSMC_SIM_ALWAYS_INLINE inline __attribute__((always_inline))
#else
#define FINGERSMC_SIM_ALWAYS_INLINE inline
#endif

namespace fingersmc::sim::detail {

constexpr int kStates = 6;        // theta (3), omega (3)
constexpr int kEnergyStates = 3;  // input work, viscous loss, fault work
constexpr int kRoots = 2;         // see PlantDynamics::roots()
constexpr int kMaxStates = kStates + kEnergyStates;
/// The own loops' state vectors, kMaxStates rounded up to an even length:
/// Eigen vectorizes a fixed-size vector of doubles only then (SSE2 takes
/// two at a time). The entries past PlantDynamics::n stay 0.
constexpr int kPaddedStates = (kMaxStates + 1) / 2 * 2;

/// The root functions a stepper watches during one segment, and the
/// direction of each crossing that counts (-1 falling, +1 rising, 0 both).
struct RootSetup {
  int count = 0;  ///< 0 (no events possible) or kRoots
  int direction[kRoots] = {0, 0};
};

/// The finger's equations in the phase of the current segment. The plant
/// sets u, phase and slide_sign before each segment; the steppers only
/// read them (through rhs() and roots()).
struct PlantDynamics {
  explicit PlantDynamics(const PlantOptions& o);

  Model<double> model;
  FaultOptions fault;
  /// Length of the state array: kStates, plus kEnergyStates with energy accounting.
  int n = kStates;
  JointVector<double> u = JointVector<double>::Zero();
  PipPhase phase = PipPhase::no_fault;
  double slide_sign = 1.0;  // sign of th2' while sliding (exact model)

  bool faultOnAt(double time) const noexcept {
    return fault.enabled && fault.mu_Nm > 0.0 && time >= fault.time_s;
  }

  /// The friction torque f that keeps th2'' = 0 with th2' = 0 (spec 3):
  /// f = -(M^-1 h)_2 / (M^-1)_22, h = u - C - G.
  double holdingTorque(const JointVector<double>& theta, const JointVector<double>& omega,
                       const JointVector<double>& input) const noexcept;

  /// tau_d,2 in a given phase (spec 3, paper eq. (17)).
  double faultTorqueIn(PipPhase ph, double sign, const JointVector<double>& theta,
                       const JointVector<double>& omega, const JointVector<double>& input) const noexcept;

  /// The phase (and sliding sign) that holds right after `time` in state x
  /// for the input `input`, given the phase before it (spec 3: stick when
  /// th2' is zero and |f| <= mu, slide towards sign(-f) otherwise).
  void classify(double time, const JointState<double>& x, const JointVector<double>& input, PipPhase& ph,
                double& sign) const noexcept;

  /// The events of the current phase: none without the fault or with the
  /// regularized model, else the stop (sliding) or the breakaway (stuck).
  RootSetup rootSetup() const noexcept;

  /// ydot = f(y) for the n entries of y. Returns 0, or 1 (recoverable:
  /// the integrator retries with a smaller step) for a non-finite result.
  int rhs(const double* y, double* ydot) const noexcept;
  /// The same, with the sines and cosines of y's angles given (`trig`,
  /// which the caller may take from a nearby state: trigNear()).
  int rhs(const double* y, double* ydot, const Trig<double>& trig) const noexcept;

  /// Root functions (spec 3) into g[kRoots]: sliding: g0 = th2' (the
  /// stop), g1 = 1; stuck: g0 = mu - f, g1 = mu + f (breakaway at f = +mu
  /// or -mu).
  void roots(const double* y, double* g) const noexcept;
};

// The functions the integrators call at every stage are inline, and the
// right-hand side and the root functions are forced into the steppers'
// callbacks: a call through one more function per stage is a measurable
// part of a right-hand side this small.

inline double PlantDynamics::holdingTorque(const JointVector<double>& theta, const JointVector<double>& omega,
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

inline double PlantDynamics::faultTorqueIn(PipPhase ph, double sign, const JointVector<double>& theta,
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

FINGERSMC_SIM_ALWAYS_INLINE int PlantDynamics::rhs(const double* y, double* dd) const noexcept {
  return rhs(y, dd, Trig<double>(JointVector<double>(y[0], y[1], y[2])));
}

FINGERSMC_SIM_ALWAYS_INLINE int PlantDynamics::rhs(const double* y, double* dd,
                                                   const Trig<double>& tr) const noexcept {
  const JointVector<double> theta(y[0], y[1], y[2]);
  JointVector<double> omega(y[3], y[4], y[5]);
  const bool stuck = phase == PipPhase::stuck;
  if (stuck) omega(1) = 0.0;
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

FINGERSMC_SIM_ALWAYS_INLINE void PlantDynamics::roots(const double* y, double* g) const noexcept {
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
