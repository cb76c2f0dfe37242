// SPDX-License-Identifier: BSD-3-Clause
// The right-hand side and the event functions of the simulated finger
// (internal to src/sim/): paper eq. (1) with the PIP fault of paper
// eq. (17) in the phase the stick-slip rules of spec 3 give, on the flat
// state array every stepper integrates. No SUNDIALS type here: the
// steppers adapt these functions to their integrator's callbacks.
#pragma once

#include "fingersmc/dynamics.hpp"
#include "fingersmc/sim/plant.hpp"

namespace fingersmc::sim::detail {

constexpr int kStates = 6;        // theta (3), omega (3)
constexpr int kEnergyStates = 3;  // input work, viscous loss, fault work
constexpr int kRoots = 2;         // see PlantDynamics::roots()
constexpr int kMaxStates = kStates + kEnergyStates;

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

  /// Root functions (spec 3) into g[kRoots]: sliding: g0 = th2' (the
  /// stop), g1 = 1; stuck: g0 = mu - f, g1 = mu + f (breakaway at f = +mu
  /// or -mu).
  void roots(const double* y, double* g) const noexcept;
};

}  // namespace fingersmc::sim::detail
