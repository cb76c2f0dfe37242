// SPDX-License-Identifier: BSD-3-Clause
// No heap in the step() of all four controllers, for float and double:
// built with Eigen's runtime malloc guard (EIGEN_RUNTIME_NO_MALLOC, NDEBUG
// off) and a counting operator new.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <type_traits>
#include <vector>

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/sliding_mode.hpp"

using namespace fingersmc;

// ---------------------------------------------------------------------------
// No heap in step(): Eigen's guard (EIGEN_RUNTIME_NO_MALLOC makes any Eigen
// heap allocation assert while set_is_malloc_allowed(false)) and a count of
// every operator new in the process.
#if !defined(EIGEN_RUNTIME_NO_MALLOC) || defined(NDEBUG)
#error "this test needs EIGEN_RUNTIME_NO_MALLOC and assertions (NDEBUG undefined)"
#endif

#include "counting_new.hpp"

TEMPLATE_PRODUCT_TEST_CASE("step() allocates nothing", "",
                           (SlidingModeController, ModelSlidingModeController, ComputedTorqueController,
                            PidController),
                           (float, double)) {
  using C = TestType;
  using S = typename std::decay_t<decltype(C().u())>::Scalar;
  using V = JointVector<S>;
  typename C::Options o;
  o.safety.max_abs_torque_Nm = V::Constant(S(4e-3));  // exercise the clamp path too
  C c(o);
  const V th0(S(0.2), S(0.3), S(0.1));
  JointState<S> x;
  x.theta = th0;
  ReferenceSample<S> r;
  TendonForces<S> f;
  S sum = S(0);
  const int before = heapcheck::news.load();
  heapcheck::armed = true;
  Eigen::internal::set_is_malloc_allowed(false);
  c.reset(th0);
  for (int k = 0; k < 200; ++k) {
    const S t = S(k) * S(1e-3);
    using std::sin;
    r.theta = th0 + V::Constant(S(0.3) * sin(S(6) * t));
    r.omega = V::Constant(S(1.8) * std::cos(S(6) * t));
    r.alpha = V::Constant(S(-10.8) * sin(S(6) * t));
    sum += c.step(x, r).sum();
    sum += c.step(x, r, f).sum() + f.flexor.sum();
    x.theta += S(1e-3) * V::Constant(S(1));
  }
  x.theta(1) = std::numeric_limits<S>::quiet_NaN();  // the fault path too
  sum += c.step(x, r, f).sum();
  const bool valid = C::validate(o).ok();
  Eigen::internal::set_is_malloc_allowed(true);
  heapcheck::armed = false;
  CHECK(heapcheck::news.load() == before);  // no operator new while the guard was on
  CHECK(valid);
  CHECK(std::isfinite(static_cast<double>(sum)));
  CHECK(c.fault());
}

TEST_CASE("the counting operator new and Eigen's guard do detect an allocation") {
  // The check above cannot pass vacuously: a heap allocation is seen.
  const int before = heapcheck::news.load();
  heapcheck::armed = true;
  auto* p = new std::vector<int>(10);
  heapcheck::armed = false;
  delete p;
  CHECK(heapcheck::news.load() > before);
  // Eigen counts through the same switch; a dynamic matrix would assert
  // with the guard off, so only the flag's state is checked here.
  Eigen::internal::set_is_malloc_allowed(false);
  CHECK_FALSE(Eigen::internal::is_malloc_allowed());
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(Eigen::internal::is_malloc_allowed());
}
