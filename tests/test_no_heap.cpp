// SPDX-License-Identifier: BSD-3-Clause
// No heap on the control path (firmware has none): every model, kinematics, dynamics
// and tendon function and the SlidingModeController run, for float and
// double, with Eigen's runtime malloc guard armed and with a counting
// global operator new; both must stay at zero. Local checks show that each
// guard does trip on a deliberate allocation, so the test can fail.
//
// Eigen's guard (EIGEN_RUNTIME_NO_MALLOC) reports through eigen_assert. It
// is defined here to count failures instead of aborting, so that a failure
// is reported by Catch2 with the offending region's name, and so that the
// deliberate trip below can be observed. NDEBUG is undefined as well (also
// in tests/core.cmake) so that no assertion is compiled out.
#undef NDEBUG
#ifndef EIGEN_RUNTIME_NO_MALLOC  // also set by tests/core.cmake
#define EIGEN_RUNTIME_NO_MALLOC
#endif
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace heapcheck {
/// Failed Eigen assertions (the malloc guard among them) since the last reset.
inline std::atomic<int> eigen_assert_failures{0};
}  // namespace heapcheck

#define eigen_assert(x)                                      \
  do {                                                       \
    if (!(x)) heapcheck::eigen_assert_failures.fetch_add(1); \
  } while (false)

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/kinematics.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "fingersmc/spd_solve.hpp"
#include "fingersmc/tendons.hpp"

#include "counting_new.hpp"

namespace {

/// Counts of one armed region: Eigen guard trips and operator new calls.
struct Counts {
  int eigen = 0;
  int news = 0;
};

/// Runs f with both guards armed and returns what they saw. Nothing in f
/// may use Catch2 (its macros allocate); results go to the caller's sink.
template <class F>
Counts armed(F f) {
  heapcheck::eigen_assert_failures = 0;
  heapcheck::news = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  heapcheck::armed = true;
  f();
  heapcheck::armed = false;
  Eigen::internal::set_is_malloc_allowed(true);
  return Counts{heapcheck::eigen_assert_failures.load(), heapcheck::news.load()};
}

/// Every core function once, for one scalar type; the results are summed
/// into `sink` so that nothing is optimized away.
template <class S>
void everyCoreFunction(const fingersmc::Model<S>& model, const fingersmc::JointVector<S>& th,
                       const fingersmc::JointVector<S>& om, S& sink) {
  using namespace fingersmc;
  using V = JointVector<S>;
  // Model and parameters.
  const Params<S> p = model.params();
  const Model<S> m2(p);
  sink += m2.inertial().k1 + tendonLeverArm(p, 1);
  const ValidationReport vr = validate(p);
  sink += S(vr.total());
  // Kinematics.
  const Trig<S> t(th);
  const FingerPoints<S> pts = jointPositions(m2, t);
  sink += pts.tip.sum() + fingertipPosition(m2, t).sum() + fingertipJacobian(m2, t).sum();
  for (int i = 0; i < kJoints; ++i) {
    sink +=
        linkPoint(m2, t, i, S(0.004), S(0.001)).sum() + linkPointJacobian(m2, t, i, S(0.004), S(0.001)).sum();
    sink += centreOfMass(m2, t, i).sum() + centreOfMassJacobian(m2, t, i).sum();
    sink += flexorAttachment(m2, t, i).sum() + flexorAttachmentJacobian(m2, t, i).sum();
    sink += extensorAttachment(m2, t, i).sum() + extensorAttachmentJacobian(m2, t, i).sum();
  }
  // Dynamics.
  const JointMatrix<S> M = massMatrix(m2, t);
  sink += M.sum() + coriolisCentrifugal(m2, t, om).sum() + viscousFriction(m2, om).sum();
  sink += coriolisVector(m2, t, om).sum() + coriolisMatrix(m2, t, om).sum() + gravityVector(m2, t).sum();
  const DynamicsTerms<S> d = dynamicsTerms(m2, t, om);
  sink += d.M.sum() + d.C.sum() + d.G.sum();
  const V u = inverseDynamics(m2, th, om, V(S(1), S(-2), S(3)), V(S(0), S(1e-4), S(0)));
  sink += u.sum() + forwardDynamics(m2, th, om, u).sum() + forwardDynamics(m2, th, om, u, V::Zero()).sum();
  sink += kineticEnergy(m2, th, om) + potentialEnergy(m2, th);
  const Ldlt3<S> f(M);
  sink += f.solve(u).sum() + f.inverse().sum() + S(f.positive()) + solveSpd3(M, u).sum();
  // Tendons.
  const TendonMap<S> R = tendonMap(m2, t);
  sink += flexorForcesAppendixB(p, th, u).sum() + extensorForcesAppendixB(p, th, u).sum();
  AllocationOptions<S> ao;
  ao.pretension_N = S(0.05);
  ao.max_flexor_N(2) = S(0.5);
  sink += S(validate(ao).total());
  TendonForces<S> forces;
  sink += S(static_cast<int>(allocateTendonForces(R, u, ao, forces)));
  sink += forces.flexor.sum() + forces.extensor.sum() + R.jointTorques(forces).sum();
  // The sliding-mode controller: construction, validation, reset, both steps.
  using Controller = SlidingModeController<S>;
  typename Controller::Options o;
  sink += S(Controller::validate(o).total());
  Controller c(o);
  c.reset(th);
  JointState<S> x;
  x.theta = th;
  x.omega = om;
  ReferenceSample<S> r;
  r.theta = th + V::Constant(S(0.01));
  for (int k = 0; k < 10; ++k) {
    sink += c.step(x, r).sum();
    sink += c.step(x, r, forces).sum();
  }
  // A faulting input (NaN) takes the fault path, also without heap.
  x.theta(1) = std::numeric_limits<S>::quiet_NaN();
  sink += c.step(x, r, forces).sum() + S(c.faultCount());
}

template <class S>
void checkNoHeap() {
  const fingersmc::Model<S> model;
  const fingersmc::JointVector<S> th(S(0.3), S(0.7), S(0.2)), om(S(2), S(-1), S(3));
  S sink = S(0);
  const Counts c = armed([&] { everyCoreFunction(model, th, om, sink); });
  CHECK(c.eigen == 0);
  CHECK(c.news == 0);
  // The sink is finite except for the NaN fault step's held output, which
  // stays finite by design: a NaN here would mean a result went wrong.
  CHECK(std::isfinite(sink));
}

}  // namespace

TEST_CASE("the guards trip on a deliberate allocation (the test can fail)") {
  // A dynamic Eigen matrix goes through Eigen's aligned_malloc: the guard
  // must see it.
  const Counts eig = armed([] {
    Eigen::MatrixXd m(4, 4);
    m.setZero();
  });
  CHECK(eig.eigen > 0);
  // A std::vector goes through operator new: the counter must see it.
  const Counts vec = armed([] {
    std::vector<int> v(16, 1);
    (void)v;
  });
  CHECK(vec.news > 0);
  // Aligned new (C++17) is counted too. The pointer goes through a
  // volatile so that the compiler may not elide the new/delete pair.
  struct alignas(64) Wide {
    double x[8];
  };
  static Wide* volatile keep = nullptr;
  const Counts aligned = armed([] {
    keep = new Wide{};
    delete keep;
  });
  CHECK(aligned.news > 0);
  // The region gives Eigen its heap back (Catch2 and the rest need it).
  CHECK(Eigen::internal::is_malloc_allowed());
}

TEST_CASE("every core function and the controller step run without heap, in double") {
  checkNoHeap<double>();
}

TEST_CASE("every core function and the controller step run without heap, in float") { checkNoHeap<float>(); }
