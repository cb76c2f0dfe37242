// SPDX-License-Identifier: BSD-3-Clause
// The closed loop of the controller tests: any controller of the common
// interface (controller_base.hpp) against the RK4 test plant, sample k at
// t_k = k dt (spec 7), with every signal of every sample recorded.
#pragma once

#include <cstddef>
#include <type_traits>
#include <vector>

#include "fingersmc/constants.hpp"
#include "paper_reference.hpp"
#include "rk4_plant.hpp"

namespace fingersmc::test {

inline constexpr double kRadToDeg = Constants<double>::rad_to_deg;
inline constexpr int kSamples = 960;    // 0.96 s, the last data sample (spec 7)
inline constexpr int kFaultTick = 500;  // t_fault = 0.5 s (spec 7)

/// The signals of a run, one entry per sample.
struct Trace {
  std::vector<JointVector<double>> e, sigma, u, u_eq_hat, theta, omega;
  std::vector<ReferenceSample<double>> ref;
  /// max |e_k| per joint over the samples from..to-1 (all by default) [rad].
  JointVector<double> maxAbsError(std::size_t from = 0, std::size_t to = ~std::size_t(0)) const {
    JointVector<double> m = JointVector<double>::Zero();
    for (std::size_t k = from; k < to && k < e.size(); ++k) m = m.cwiseMax(e[k].cwiseAbs());
    return m;
  }
};

/// The paper's reference as a function of the sample index.
inline auto defaultRef() {
  return [](int k) { return paperReference().evaluate(k * kDt); };
}

/// Closed loop from (th, w) over `samples` samples, the controller in its
/// scalar S (state and reference rounded to S), the plant in double; the
/// plant's fault (if mu_Nm > 0) acts from fault_tick on.
template <class Controller, class RefFn>
Trace runLoop(Controller& c, const Rk4Plant& plant, RefFn reference, JointVector<double> th,
              JointVector<double> w, int samples, int fault_tick = kFaultTick) {
  using S = typename std::decay_t<decltype(c.u())>::Scalar;
  Trace tr;
  c.reset(th.cast<S>());
  for (int k = 0; k <= samples; ++k) {
    const ReferenceSample<double> r = reference(k);
    JointState<S> x;
    x.theta = th.cast<S>();
    x.omega = w.cast<S>();
    const JointVector<double> u = c.step(x, r.template cast<S>()).template cast<double>();
    tr.e.push_back(r.theta - th);
    tr.sigma.push_back(c.sigma().template cast<double>());
    tr.u.push_back(u);
    tr.u_eq_hat.push_back(c.uEqHat().template cast<double>());
    tr.theta.push_back(th);
    tr.omega.push_back(w);
    tr.ref.push_back(r);
    if (k < samples) plant.advance(plant.mu_Nm > 0.0 && k >= fault_tick, th, w, u);
  }
  return tr;
}

/// The paper scenario (spec 7): th(0) = th_r(0), th'(0) = 0, the PIP fault
/// mu_Nm from 0.5 s, the plant's parameters plant_params.
template <class Controller>
Trace run(Controller& c, double mu_Nm, int samples = kSamples, const Params<double>& plant_params = {}) {
  Rk4Plant plant;
  plant.model = Model<double>(plant_params);
  plant.mu_Nm = mu_Nm;
  return runLoop(c, plant, defaultRef(), paperReference().evaluate(0.0).theta, JointVector<double>::Zero(),
                 samples);
}

}  // namespace fingersmc::test
