// SPDX-License-Identifier: BSD-3-Clause
// The equivalent-control filter (paper eq. (15), spec 5): the sampled
// filter against the continuous first-order response and against the
// backward-Euler difference equation.
#include <catch2/catch.hpp>

#include <cmath>

#include "fingersmc/filter.hpp"
#include "fingersmc/types.hpp"

using fingersmc::FilterDiscretization;
using fingersmc::filterPole;
using fingersmc::filterStep;

TEMPLATE_TEST_CASE("ZOH filter step response equals the analytic first-order response at every sample", "",
                   float, double) {
  using S = TestType;
  for (const double tau : {1e-3, 2.5e-3, 0.05}) {
    const S dt = S(1e-3);
    const S p = filterPole(FilterDiscretization::zero_order_hold, dt, S(tau));
    // Unit step applied at t = 0 and held (ZOH): x_{k-1} = 1 for k >= 1.
    // Continuous response y(t) = 1 - exp(-t / T), sampled at t_k = k dt.
    S y = S(0);
    for (int k = 1; k <= 400; ++k) {
      y = filterStep(p, y, S(1));
      const double exact = 1.0 - std::exp(-k * 1e-3 / tau);
      // The recursion accumulates one rounding per step, damped by p < 1:
      // 20 ulp of the scalar type bound it.
      const double tol = 20.0 * static_cast<double>(std::numeric_limits<S>::epsilon());
      CHECK(static_cast<double>(y) == Approx(exact).margin(tol));
    }
  }
}

TEMPLATE_TEST_CASE("backward-Euler filter satisfies its difference equation", "", float, double) {
  using S = TestType;
  const S dt = S(1e-3), tau = S(1e-3);
  const S p = filterPole(FilterDiscretization::backward_euler, dt, tau);
  CHECK(p == Approx(0.5));  // T / (T + dt) with T = dt
  // A varying input; the output must satisfy T (y_k - y_{k-1}) / dt =
  // x_{k-1} - y_k at every sample (filter.hpp).
  S y_prev = S(0.3);
  const double tol = 10.0 * static_cast<double>(std::numeric_limits<S>::epsilon());
  for (int k = 1; k <= 200; ++k) {
    const S x_prev = S(std::sin(0.07 * k) + 0.5);
    const S y = filterStep(p, y_prev, x_prev);
    const double lhs = static_cast<double>(tau) * (static_cast<double>(y) - static_cast<double>(y_prev)) /
                       static_cast<double>(dt);
    const double rhs = static_cast<double>(x_prev) - static_cast<double>(y);
    CHECK(lhs == Approx(rhs).margin(tol));
    y_prev = y;
  }
  // Step response of the backward-Euler filter: 1 - (T / (T + dt))^k, slower
  // than the ZOH one (p = 0.5 > exp(-1) = 0.368).
  S y = S(0);
  for (int k = 1; k <= 30; ++k) {
    y = filterStep(p, y, S(1));
    CHECK(static_cast<double>(y) == Approx(1.0 - std::pow(0.5, k)).margin(tol));
    CHECK(static_cast<double>(y) < 1.0 - std::exp(-k) + 1e-6);
  }
}

TEST_CASE("filter with T = 0 passes the previous input through") {
  CHECK(filterPole(FilterDiscretization::zero_order_hold, 1e-3, 0.0) == 0.0);
  CHECK(filterPole(FilterDiscretization::backward_euler, 1e-3, 0.0) == 0.0);
  CHECK(filterStep(0.0, 7.0, 3.0) == 3.0);
}

TEST_CASE("ZOH filter pole is exp(-dt/T) and the vector step matches per element") {
  CHECK(filterPole(FilterDiscretization::zero_order_hold, 1e-3, 1e-3) ==
        Approx(std::exp(-1.0)).epsilon(1e-15));
  const double p = filterPole(FilterDiscretization::zero_order_hold, 1e-3, 2e-3);
  const fingersmc::JointVector<double> y(1.0, -2.0, 3.0), x(0.5, 0.25, -1.0);
  const fingersmc::JointVector<double> v = filterStep(p, y, x);
  for (int i = 0; i < 3; ++i) CHECK(v(i) == filterStep(p, y(i), x(i)));
}
