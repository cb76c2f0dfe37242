// SPDX-License-Identifier: BSD-3-Clause
// Firmware-flags check of the whole core in float: compiled with
// -fno-exceptions -fno-rtti -DEIGEN_NO_MALLOC and with assertions on (no
// NDEBUG), so that Eigen's malloc guard aborts if anything heap-allocates.
// Every class template of the core is explicitly instantiated for float
// (all members, called or not), and every function is called once, so a
// float-only breakage or a heap use shows here. The test exits 0 when every
// call returned finite numbers; a build error is a failure of the normal
// build.
#include <cmath>
#include <cstdio>

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/dynamics.hpp"
#include "fingersmc/filter.hpp"
#include "fingersmc/kinematics.hpp"
#include "fingersmc/model.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/params.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/reference.hpp"
#include "fingersmc/safety.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "fingersmc/spd_solve.hpp"
#include "fingersmc/status.hpp"
#include "fingersmc/tendons.hpp"
#include "fingersmc/trig.hpp"
#include "fingersmc/types.hpp"
// The generated TU freestanding_all_headers.cpp includes every core header
// (also those added later) with the same flags.

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "freestanding_check must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "freestanding_check must be compiled with -fno-rtti"
#endif
#ifndef EIGEN_NO_MALLOC
#error "freestanding_check must be compiled with -DEIGEN_NO_MALLOC"
#endif
#ifdef NDEBUG
#error "freestanding_check needs assertions on (Eigen's malloc guard is an assertion)"
#endif

namespace fingersmc {
// Every member of every class template, for float.
template struct Params<float>;
template class Model<float>;
template struct Trig<float>;
template struct Ldlt3<float>;
template struct TendonMap<float>;
template struct AllocationOptions<float>;
template struct SafetyLimits<float>;
template struct PolynomialReference<float>;
template class SlidingModeController<float>;
template class ModelSlidingModeController<float>;  // the baselines
template class ComputedTorqueController<float>;
template class PidController<float>;
template struct TendonForces<float>;
template struct JointState<float>;
template struct ReferenceSample<float>;
template struct DynamicsTerms<float>;
template struct FingerPoints<float>;
}  // namespace fingersmc

namespace {

int failures = 0;

template <class Derived>
void expectFinite(const char* what, const Eigen::MatrixBase<Derived>& m) {
  if (!m.allFinite()) {
    std::printf("freestanding_check: %s is not finite\n", what);
    ++failures;
  }
}
void expectFinite(const char* what, float x) {
  if (!std::isfinite(x)) {
    std::printf("freestanding_check: %s is not finite\n", what);
    ++failures;
  }
}

using namespace fingersmc;
using F = float;

// kinematics.hpp
void checkKinematics(const Model<F>& model, const Trig<F>& t) {
  const FingerPoints<F> pts = jointPositions(model, t);
  expectFinite("jointPositions", pts.tip);
  expectFinite("fingertipPosition", fingertipPosition(model, t));
  expectFinite("linkPoint", linkPoint(model, t, 1, F(0.01), F(0.002)));
  expectFinite("linkPointJacobian", linkPointJacobian(model, t, 2, F(0.01), F(0.002)));
  expectFinite("centreOfMass", centreOfMass(model, t, 0));
  expectFinite("flexorAttachment", flexorAttachment(model, t, 1));
  expectFinite("extensorAttachment", extensorAttachment(model, t, 2));
  expectFinite("fingertipJacobian", fingertipJacobian(model, t));
  expectFinite("centreOfMassJacobian", centreOfMassJacobian(model, t, 1));
  expectFinite("flexorAttachmentJacobian", flexorAttachmentJacobian(model, t, 0));
  expectFinite("extensorAttachmentJacobian", extensorAttachmentJacobian(model, t, 2));
}

// dynamics.hpp, spd_solve.hpp. Returns the inverse-dynamics torque, the
// input of the tendon and filter checks.
JointVector<F> checkDynamics(const Model<F>& model, const Trig<F>& t, const JointVector<F>& theta,
                             const JointVector<F>& omega, const JointVector<F>& alpha) {
  const JointMatrix<F> M = massMatrix(model, t);
  expectFinite("massMatrix", M);
  expectFinite("coriolisCentrifugal", coriolisCentrifugal(model, t, omega));
  expectFinite("viscousFriction", viscousFriction(model, omega));
  expectFinite("coriolisVector", coriolisVector(model, t, omega));
  expectFinite("coriolisMatrix", coriolisMatrix(model, t, omega));
  expectFinite("gravityVector", gravityVector(model, t));
  expectFinite("dynamicsTerms", dynamicsTerms(model, t, omega).C);
  const JointVector<F> u = inverseDynamics(model, theta, omega, alpha);
  expectFinite("inverseDynamics", u);
  expectFinite("forwardDynamics", forwardDynamics(model, theta, omega, u));
  expectFinite("kineticEnergy", kineticEnergy(model, theta, omega));
  expectFinite("potentialEnergy", potentialEnergy(model, theta));
  const Ldlt3<F> ldlt(M);
  if (!ldlt.positive()) ++failures;
  expectFinite("Ldlt3::inverse", ldlt.inverse());
  expectFinite("solveSpd3", solveSpd3(M, u));
  return u;
}

// tendons.hpp, params.hpp. Leaves the allocated forces in `forces`, which
// the controller check then passes to step().
void checkTendons(const Params<F>& params, const Model<F>& model, const Trig<F>& t,
                  const JointVector<F>& theta, const JointVector<F>& u, TendonForces<F>& forces) {
  const TendonMap<F> R = tendonMap(model, t);
  expectFinite("tendonMap", R.flexor);
  expectFinite("flexorForcesAppendixB", flexorForcesAppendixB(params, theta, u));
  expectFinite("extensorForcesAppendixB", extensorForcesAppendixB(params, theta, u));
  expectFinite("tendonLeverArm", tendonLeverArm(params, 1));
  const AllocationOptions<F> allocation;
  if (!validate(allocation).ok()) ++failures;
  if (allocateTendonForces(R, u, allocation, forces) == Status::invalid_argument) ++failures;
  expectFinite("allocateTendonForces", R.jointTorques(forces));
}

// filter.hpp, safety.hpp, status.hpp
void checkFilterSafetyStatus(const JointVector<F>& u) {
  expectFinite("filterPole", filterPole(FilterDiscretization::zero_order_hold, F(1e-3), F(1e-3)));
  expectFinite("filterStep", filterStep(F(0.5), u, u));
  if (!validate(SafetyLimits<F>{}).ok()) ++failures;
  if (toString(Status::clipped)[0] != 'c') ++failures;
}

// reference.hpp, sliding_mode.hpp
void checkReferenceAndController(const JointVector<F>& theta, const JointVector<F>& omega,
                                 TendonForces<F>& forces) {
  PolynomialReference<F> reference;
  reference.order = 2;
  reference.t_end_s = F(1);
  reference.t_mid_s = F(0.5);
  reference.half_span_s = F(0.5);
  reference.coeffs[1][2] = F(0.3);
  const ReferenceSample<F> ref = reference.evaluate(F(0.25));
  expectFinite("PolynomialReference::evaluate", ref.alpha);
  expectFinite("PolynomialReference::cast", reference.cast<double>().evaluate(0.5).theta.cast<F>());
  SlidingModeController<F> controller;
  if (!SlidingModeController<F>::validate(controller.options()).ok()) ++failures;
  controller.reset(theta);
  JointState<F> x;
  x.theta = theta;
  x.omega = omega;
  expectFinite("SlidingModeController::step", controller.step(x, ref));
  expectFinite("SlidingModeController::step (forces)", controller.step(x, ref, forces));
  expectFinite("tendon forces", forces.flexor + forces.extensor);
  if (controller.fault()) ++failures;
}

}  // namespace

int main() {
  const Params<F> params;
  if (!validate(params).ok()) ++failures;
  const Model<F> model(params);
  const JointVector<F> theta(F(0.3), F(0.5), F(0.2));
  const JointVector<F> omega(F(1.0), F(-0.5), F(2.0));
  const JointVector<F> alpha(F(3.0), F(1.0), F(-2.0));
  const Trig<F> t(theta);

  checkKinematics(model, t);
  const JointVector<F> u = checkDynamics(model, t, theta, omega, alpha);
  TendonForces<F> forces;
  checkTendons(params, model, t, theta, u, forces);
  checkFilterSafetyStatus(u);
  checkReferenceAndController(theta, omega, forces);

  if (failures != 0) {
    std::printf("freestanding_check: %d failure(s)\n", failures);
    return 1;
  }
  std::printf("freestanding_check: the float core built without exceptions, RTTI or heap, and ran\n");
  return 0;
}
