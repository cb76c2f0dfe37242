// SPDX-License-Identifier: BSD-3-Clause
// Baseline: independent-joint PID with gravity feed-forward, on the same
// interface as the paper's sliding-mode controller (the comparison the
// paper argues for: SMC against PID under parameter variation).
#pragma once

#include "fingersmc/controller_base.hpp"

namespace fingersmc {

/// PidController's Options; the model gives G only.
template <class Scalar>
struct PidOptions : ControllerOptions<Scalar> {
  /// Kp: proportional gains [N m / rad]. Default (0.15, 0.02, 0.006).
  JointVector<Scalar> kp_Nm_per_rad = JointVector<Scalar>(Scalar(0.15), Scalar(0.02), Scalar(0.006));
  /// Ki: integral gains [N m / (rad s)]. Default 50 Kp: (7.5, 1, 0.3).
  JointVector<Scalar> ki_Nm_per_rad_s = JointVector<Scalar>(Scalar(7.5), Scalar(1), Scalar(0.3));
  /// Kd: derivative gains on the error rate [N m s / rad]. Default
  /// (3e-3, 3e-4, 4e-5).
  JointVector<Scalar> kd_Nms_per_rad = JointVector<Scalar>(Scalar(3e-3), Scalar(3e-4), Scalar(4e-5));
  /// I_max: bound on |I_k|, the integral torque [N m]. Default (1e-2,
  /// 3e-3, 1e-3): a few times the peak torques of the paper scenario
  /// (docs/model.md, section 10), room for a heavier or stiffer finger
  /// than the model while bounding the windup.
  JointVector<Scalar> integral_limit_Nm = JointVector<Scalar>(Scalar(1e-2), Scalar(3e-3), Scalar(1e-3));
  /// Add G(th) of the model to the output. Default true.
  bool gravity_feedforward = true;
};

/// Independent-joint PID, one call of step() per sample, per joint i:
///   e_k  = th_r - th,  e'_k = th_r' - th'   (derivative on the error rate:
///                                            measured rates, no differencing)
///   I_k  = clamp(I_{k-1} + Ki dt e_k, -I_max, I_max)   (anti-windup clamp)
///   u_k  = Kp e_k + I_k + Kd e'_k + G(th_k)
/// G from the controller's own model (optional). The joints are coupled
/// only through the plant; no mass matrix is used. When the output limit
/// clips a joint, its integral does not grow further in that direction
/// (conditional integration). Constant time, no heap, no exceptions.
///
/// The default gains are for the default finger at 1 kHz: Kp_i = J_i w_i^2,
/// Kd_i = 2 J_i w_i (critical damping of J_i alone) with J_i = M_ii at the
/// start pose and w = (100, 130, 300) rad/s, Ki_i = 50 Kp_i (the integral
/// follows disturbances slower than 20 ms), rounded. The PIP gains set the
/// stability margin of the sampled loop, since the PIP's effective inertia
/// 1 / (M^-1)_22 is a fifth of M_22; faster loops allow higher gains. How
/// they were checked and the margins measured: docs/model.md, section 10;
/// tests/test_baselines.cpp checks the tracking they give.
template <class Scalar>
class PidController : public ControllerBase<PidController<Scalar>, Scalar, PidOptions<Scalar>> {
  using Base = ControllerBase<PidController<Scalar>, Scalar, PidOptions<Scalar>>;
  friend Base;
  // G(th) needs the absolute link angles.
  using StepTrig = Trig<Scalar>;

 public:
  using Options = PidOptions<Scalar>;

  PidController() noexcept : PidController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  /// sigma() is the feedback torque Kp e_k + I_k + Kd e'_k [N m] (there is
  /// no sliding variable; it is zero when tracking is perfect and no
  /// integral is needed); uEqHat() the gravity feed-forward G(th_k) [N m]
  /// (zero without feed-forward).
  explicit PidController(const Options& options) noexcept : Base(options) {}

  /// The integral torque I_k [N m].
  const JointVector<Scalar>& integral() const noexcept { return integral_; }

 private:
  static void validateGains(const Options& o, ValidationReport& r) noexcept {
    for (int i = 0; i < kJoints; ++i) {
      checkNonNegativeFinite(r, "kp_Nm_per_rad", o.kp_Nm_per_rad(i), i);
      checkNonNegativeFinite(r, "ki_Nm_per_rad_s", o.ki_Nm_per_rad_s(i), i);
      checkNonNegativeFinite(r, "kd_Nms_per_rad", o.kd_Nms_per_rad(i), i);
      checkNonNegativeLimit(r, "integral_limit_Nm", o.integral_limit_Nm(i), i);
    }
  }

  // A zero integral; the held output starts at the gravity feed-forward.
  void start(const JointVector<Scalar>& theta0, JointVector<Scalar>& u0,
             JointVector<Scalar>& u_eq_hat0) noexcept {
    integral_.setZero();
    u_eq_hat0 =
        this->options_.gravity_feedforward ? this->holdingTorque(theta0) : JointVector<Scalar>::Zero();
    u0 = u_eq_hat0;
  }

  void propose(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref, const StepTrig& t,
               ControlProposal<Scalar>& p) noexcept {
    const Options& o = this->options_;
    const JointVector<Scalar> e = ref.theta - x.theta;
    const JointVector<Scalar> de = ref.omega - x.omega;
    const JointVector<Scalar> grown = integral_ + o.dt_s * o.ki_Nm_per_rad_s.cwiseProduct(e);
    integral_next_ = grown.cwiseMin(o.integral_limit_Nm).cwiseMax(-o.integral_limit_Nm);
    p.u_eq_hat = o.gravity_feedforward ? gravityVector(this->model_, t) : JointVector<Scalar>::Zero();
    pd_ = o.kp_Nm_per_rad.cwiseProduct(e) + o.kd_Nms_per_rad.cwiseProduct(de);
    p.sigma = pd_ + integral_next_;
    p.u = p.u_eq_hat + pd_ + integral_next_;
  }

  void accept(const JointVector<Scalar>& demand, ControlProposal<Scalar>& p, Status& status) noexcept {
    if (status == Status::clipped) {
      // Conditional integration: a joint held at its output limit does not
      // wind its integral further in the direction of the limit.
      for (int i = 0; i < kJoints; ++i) {
        const bool clipped = p.u(i) != demand(i);
        const bool winding = (integral_next_(i) - integral_(i)) * demand(i) > Scalar(0);
        if (clipped && winding) integral_next_(i) = integral_(i);
      }
      // The output follows the integral actually kept (it may fall back
      // inside the limit).
      p.sigma = pd_ + integral_next_;
      p.u = p.u_eq_hat + pd_ + integral_next_;
      status = detail::clampTorque(this->options_.safety, p.u);
    }
    integral_ = integral_next_;
  }

  JointVector<Scalar> integral_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> integral_next_ = JointVector<Scalar>::Zero();  // proposed I_k, kept by accept()
  JointVector<Scalar> pd_ = JointVector<Scalar>::Zero();             // Kp e_k + Kd e'_k of the proposal
};

}  // namespace fingersmc
