// SPDX-License-Identifier: BSD-3-Clause
// Baseline: computed-torque (inverse dynamics) control with a PD outer
// loop, on the same interface as the paper's sliding-mode controller.
#pragma once

#include "fingersmc/controller_base.hpp"

namespace fingersmc {

/// ComputedTorqueController's Options; the model gives M, C and G.
template <class Scalar>
struct ComputedTorqueOptions : ControllerOptions<Scalar> {
  /// Kp: stiffness of the error dynamics [1/s^2]. Default Lambda Gamma of
  /// the paper controller's defaults, (50 * 200, 50 * 400, 50 * 600):
  /// the error poles are then -50 and -Gamma_i 1/s, those of the
  /// sliding-mode controller with a perfect u_eq (sigma' = -Gamma sigma,
  /// e' = -Lambda e + sigma), so the two compare at equal bandwidth.
  JointVector<Scalar> kp_per_s2 = JointVector<Scalar>(Scalar(10000), Scalar(20000), Scalar(30000));
  /// Kd: damping of the error dynamics [1/s]. Default Lambda + Gamma_i =
  /// (250, 450, 650) (see kp_per_s2).
  JointVector<Scalar> kd_per_s = JointVector<Scalar>(Scalar(250), Scalar(450), Scalar(650));
};

/// Computed-torque controller, one call of step() per sample:
///   v_k = th_r'' + Kd e'_k + Kp e_k,  e = th_r - th
///   u_k = M(th_k) v_k + C(th_k, th'_k) + G(th_k)
/// with M, C, G from the controller's own model. With a perfect model the
/// error obeys e'' + Kd e' + Kp e = 0 per joint (between samples).
/// Constant time, no heap, no exceptions, no virtual calls.
template <class Scalar>
class ComputedTorqueController
    : public ControllerBase<ComputedTorqueController<Scalar>, Scalar, ComputedTorqueOptions<Scalar>> {
  using Base = ControllerBase<ComputedTorqueController<Scalar>, Scalar, ComputedTorqueOptions<Scalar>>;
  friend Base;
  // G(th) needs the absolute link angles.
  using StepTrig = Trig<Scalar>;

 public:
  using Options = ComputedTorqueOptions<Scalar>;

  ComputedTorqueController() noexcept : ComputedTorqueController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  /// sigma() is the PD acceleration Kd e'_k + Kp e_k [rad/s^2] (there is no
  /// sliding variable; it plays that role in a log: zero when tracking is
  /// perfect); uEqHat() the model feed-forward M th_r'' + C + G [N m], the
  /// counterpart of the equivalent control. The held output starts at
  /// G(theta0): the finger holding itself.
  explicit ComputedTorqueController(const Options& options) noexcept : Base(options) {}

 private:
  static void validateGains(const Options& o, ValidationReport& r) noexcept {
    for (int i = 0; i < kJoints; ++i) {
      checkPositiveFinite(r, "kp_per_s2", o.kp_per_s2(i), i);
      checkPositiveFinite(r, "kd_per_s", o.kd_per_s(i), i);
    }
  }

  void propose(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref, const StepTrig& t,
               ControlProposal<Scalar>& p) const noexcept {
    const Options& o = this->options_;
    p.sigma = o.kd_per_s.cwiseProduct(ref.omega - x.omega) + o.kp_per_s2.cwiseProduct(ref.theta - x.theta);
    const JointMatrix<Scalar> M = massMatrix(this->model_, t);
    p.u_eq_hat = M * ref.alpha + coriolisVector(this->model_, t, x.omega) + gravityVector(this->model_, t);
    p.u = p.u_eq_hat + M * p.sigma;
  }
};

}  // namespace fingersmc
