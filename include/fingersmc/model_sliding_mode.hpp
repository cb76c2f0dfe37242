// SPDX-License-Identifier: BSD-3-Clause
// Baseline: sliding-mode control with the equivalent control computed from
// the controller's model (paper eqs. (12)-(14)) and a boundary layer in
// place of the paper's filter (eq. (15)).
#pragma once

#include "fingersmc/controller_base.hpp"

namespace fingersmc {

/// ModelSlidingModeController's Options; the model gives M, C and G.
template <class Scalar>
struct ModelSlidingModeOptions : ControllerOptions<Scalar> {
  /// Lambda: sliding-surface slopes [1/s]. Default 50 on every joint, as
  /// the paper's controller (spec 7).
  JointVector<Scalar> lambda_per_s = JointVector<Scalar>::Constant(Scalar(50));
  /// Gamma: reaching gains inside the boundary layer [1/s]. Default
  /// (200, 400, 600), paper Table 2.
  JointVector<Scalar> gamma_per_s = JointVector<Scalar>(Scalar(200), Scalar(400), Scalar(600));
  /// Phi: boundary-layer widths on sigma [rad/s]. Default 5 rad/s per
  /// joint, above the |sigma| of the paper scenario's start transient and
  /// fault (docs/model.md, section 10), so that the layer is not left
  /// there and the cap Gamma phi = 1000..3000 rad/s^2 only bounds the
  /// torque of large errors. +inf: no saturation.
  JointVector<Scalar> boundary_layer_rad_s = JointVector<Scalar>::Constant(Scalar(5));
};

/// Model-based sliding-mode controller, one call of step() per sample:
///   sigma_k = Lambda e_k + e'_k,  e = th_r - th                     (eq. (5))
///   u_eq_k  = M(th_k) (th_r'' + Lambda e'_k) + C(th_k, th'_k) + G(th_k)
///                                                  (eq. (12) with [GB]^-1 = M)
///   u_k     = u_eq_k + M(th_k) Gamma Phi sat(Phi^-1 sigma_k)         (eq. (14))
/// with M, C, G from the controller's own model and sat(x) = clamp(x, -1, 1).
/// Inside the boundary layer |sigma_i| <= phi_i this is exactly eq. (14)
/// (sigma' = -Gamma sigma for a perfect model); outside it the reaching
/// acceleration is capped at Gamma_i phi_i, which bounds the torque that a
/// large error or a start transient demands. phi = +inf gives eq. (14).
/// Unlike the paper's controller it relies on the model for u_eq, which is
/// what the paper's filter avoids: compare them under a model mismatch.
/// Constant time, no heap, no exceptions, no virtual calls.
template <class Scalar>
class ModelSlidingModeController
    : public ControllerBase<ModelSlidingModeController<Scalar>, Scalar, ModelSlidingModeOptions<Scalar>> {
  using Base = ControllerBase<ModelSlidingModeController<Scalar>, Scalar, ModelSlidingModeOptions<Scalar>>;
  friend Base;
  // G(th) needs the absolute link angles.
  using StepTrig = Trig<Scalar>;

 public:
  using Options = ModelSlidingModeOptions<Scalar>;

  ModelSlidingModeController() noexcept : ModelSlidingModeController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  /// sigma() is sigma_k [rad/s], uEqHat() the computed u_eq_k [N m]. The
  /// held output (what a fault at the first step returns) starts at
  /// G(theta0) of the model: the finger holding itself against gravity.
  explicit ModelSlidingModeController(const Options& options) noexcept : Base(options) {}

 private:
  static void validateGains(const Options& o, ValidationReport& r) noexcept {
    for (int i = 0; i < kJoints; ++i) {
      checkPositiveFinite(r, "lambda_per_s", o.lambda_per_s(i), i);
      checkPositiveFinite(r, "gamma_per_s", o.gamma_per_s(i), i);
      checkLimit(r, "boundary_layer_rad_s", o.boundary_layer_rad_s(i), i);
    }
  }

  void propose(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref, const StepTrig& t,
               ControlProposal<Scalar>& p) const noexcept {
    const Options& o = this->options_;
    const JointVector<Scalar> e = ref.theta - x.theta;
    const JointVector<Scalar> de = ref.omega - x.omega;
    p.sigma = o.lambda_per_s.cwiseProduct(e) + de;  // eq. (5)
    const JointMatrix<Scalar> M = massMatrix(this->model_, t);
    p.u_eq_hat = M * (ref.alpha + o.lambda_per_s.cwiseProduct(de)) +
                 coriolisVector(this->model_, t, x.omega) + gravityVector(this->model_, t);  // eq. (12)
    // Phi sat(sigma / Phi) = clamp(sigma, -Phi, Phi); exact for Phi = inf.
    const JointVector<Scalar> layer = o.boundary_layer_rad_s;
    const JointVector<Scalar> s_sat = p.sigma.cwiseMin(layer).cwiseMax(-layer);
    p.u = p.u_eq_hat + M * o.gamma_per_s.cwiseProduct(s_sat);  // eq. (14)
  }
};

}  // namespace fingersmc
