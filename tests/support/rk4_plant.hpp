// SPDX-License-Identifier: BSD-3-Clause
// The plant of the controller tests, integrated inside the test by a
// fixed-step classic RK4 from forwardDynamics() alone, independent of
// fingersmc::sim: the controllers are checked against a plant that shares
// no code with the simulator.
#pragma once

#include <cmath>

#include "fingersmc/dynamics.hpp"

namespace fingersmc::test {

/// Sampling time of the paper scenario [s] (spec 7).
inline constexpr double kDt = 1e-3;

/// Paper eq. (1) with u held over each sample (spec 5). The PIP Coulomb
/// fault (spec 3) is approximated by a smooth -mu tanh(th2' / eps): with
/// eps = 1e-3 rad/s the closed-loop maxima differ from eps = 1e-2 rad/s by
/// under 1e-4 deg, and h = 5 us (200 substeps per 1 ms sample) keeps RK4
/// stable on it.
struct Rk4Plant {
  Model<double> model{};
  double mu_Nm = 0.0;
  double eps_rad_s = 1e-3;
  int substeps = 200;

  /// Advances the state (th, w) over one sample with the torque u held;
  /// fault_on switches the PIP friction on.
  void advance(bool fault_on, JointVector<double>& th, JointVector<double>& w,
               const JointVector<double>& u) const {
    using V3 = JointVector<double>;
    const double h = kDt / substeps;
    auto acc = [&](const V3& q, const V3& dq) {
      V3 tau = V3::Zero();
      if (fault_on) tau(1) = -mu_Nm * std::tanh(dq(1) / eps_rad_s);
      return forwardDynamics(model, q, dq, u, tau);
    };
    for (int i = 0; i < substeps; ++i) {
      const V3 k1q = w, k1w = acc(th, w);
      const V3 k2q = w + 0.5 * h * k1w, k2w = acc(th + 0.5 * h * k1q, w + 0.5 * h * k1w);
      const V3 k3q = w + 0.5 * h * k2w, k3w = acc(th + 0.5 * h * k2q, w + 0.5 * h * k2w);
      const V3 k4q = w + h * k3w, k4w = acc(th + h * k3q, w + h * k3w);
      th += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
  }
};

}  // namespace fingersmc::test
