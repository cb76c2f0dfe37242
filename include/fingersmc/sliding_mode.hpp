// SPDX-License-Identifier: BSD-3-Clause
// The paper's sliding-mode controller (section 3, eqs. (5), (15), (16);
// spec 5): the equivalent control is not computed from a model but
// estimated by a first-order low-pass filter of the past control.
#pragma once

#include <cstdint>

#include "fingersmc/controller_base.hpp"
#include "fingersmc/filter.hpp"

namespace fingersmc {

/// How the filter state starts at reset (spec 7).
enum class FilterStart : std::uint8_t {
  gravity,  ///< u_eq_hat and u_{-1} start at G(th(0)) of the controller's model (default)
  zero,     ///< cold start: both start at 0
};

/// SlidingModeController's Options; the model gives M and the gravity
/// start.
template <class Scalar>
struct SlidingModeOptions : ControllerOptions<Scalar> {
  /// Lambda: sliding-surface slopes [1/s]. Default 50 on every joint
  /// (spec 7; 100 is unstable at 1 kHz).
  JointVector<Scalar> lambda_per_s = JointVector<Scalar>::Constant(Scalar(50));
  /// Gamma: reaching gains [1/s]. Default (200, 400, 600), paper Table 2.
  JointVector<Scalar> gamma_per_s = JointVector<Scalar>(Scalar(200), Scalar(400), Scalar(600));
  /// T: time constant of the equivalent-control filter [s]. Default
  /// 1 ms (paper Table 2). 0 disables filtering (u_eq_hat_k = u_{k-1}).
  Scalar filter_tau_s = Scalar(0.001);
  /// Filter discretization. Default: exact zero-order hold (spec 5).
  FilterDiscretization discretization = FilterDiscretization::zero_order_hold;
  /// Filter start at reset(). Default: gravity (spec 7).
  FilterStart filter_start = FilterStart::gravity;
};

/// Fixed-step sliding-mode controller, one call of step() per sample:
///   sigma_k    = Lambda e_k + e'_k,  e = th_r - th           (paper eq. (5))
///   u_eq_hat_k = p u_eq_hat_{k-1} + (1 - p) u_{k-1}          (eq. (15), spec 5)
///   u_k        = u_eq_hat_k + M(th_k) Gamma sigma_k          (eq. (16))
/// with M from the controller's own model, which may differ from the plant.
/// Constant time, no heap, no exceptions, no virtual calls.
template <class Scalar>
class SlidingModeController
    : public ControllerBase<SlidingModeController<Scalar>, Scalar, SlidingModeOptions<Scalar>> {
  using Base = ControllerBase<SlidingModeController<Scalar>, Scalar, SlidingModeOptions<Scalar>>;
  friend Base;
  // M(th) alone on the control path: the relative angles suffice.
  using StepTrig = RelativeTrig<Scalar>;

 public:
  using Options = SlidingModeOptions<Scalar>;

  /// A controller with the default options (the paper scenario).
  SlidingModeController() noexcept : SlidingModeController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  /// sigma() is sigma_k [rad/s], uEqHat() the filtered u_eq_hat_k [N m].
  explicit SlidingModeController(const Options& options) noexcept
      : Base(options),
        pole_(fingersmc::filterPole<Scalar>(options.discretization, options.dt_s, options.filter_tau_s)) {}

  /// The filter pole p (spec 5).
  Scalar filterPole() const noexcept { return pole_; }

 private:
  static void validateGains(const Options& o, ValidationReport& r) noexcept {
    for (int i = 0; i < kJoints; ++i) {
      checkPositiveFinite(r, "lambda_per_s", o.lambda_per_s(i), i);
      checkPositiveFinite(r, "gamma_per_s", o.gamma_per_s(i), i);
    }
    checkNonNegativeFinite(r, "filter_tau_s", o.filter_tau_s);
  }

  // u_eq_hat and u_{-1} both start at G(th(0)) of the controller's model,
  // or at zero for a cold start (spec 7).
  void start(const JointVector<Scalar>& theta0, JointVector<Scalar>& u0,
             JointVector<Scalar>& u_eq_hat0) noexcept {
    u0 = this->options_.filter_start == FilterStart::gravity ? this->holdingTorque(theta0)
                                                             : JointVector<Scalar>::Zero();
    u_eq_hat0 = u0;
  }

  void propose(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref, const StepTrig& t,
               ControlProposal<Scalar>& p) const noexcept {
    const Options& o = this->options_;
#if defined(FINGERSMC_SIMD_TRIG)
    if constexpr (detail::kJointLanes<Scalar>) {
      proposeOnLanes<detail::JointLanes<Scalar>>(x, ref, massMatrix(this->model_, t), p);
      return;
    }
#endif
    p.sigma = o.lambda_per_s.cwiseProduct(ref.theta - x.theta) + (ref.omega - x.omega);    // eq. (5)
    p.u_eq_hat = filterStep(pole_, this->u_eq_hat_, this->u_);                             // eq. (15), spec 5
    p.u = p.u_eq_hat + massMatrix(this->model_, t) * o.gamma_per_s.cwiseProduct(p.sigma);  // eq. (16)
  }

#if defined(FINGERSMC_SIMD_TRIG)
  // propose() on SIMD lanes (joint_lanes.hpp): the same operations in the
  // same order as the Eigen expressions above, one instruction per joint
  // triple instead of three.
  // A member template, so that an explicit instantiation of the class for
  // double does not instantiate it.
  template <class L>
  void proposeOnLanes(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref,
                      const JointMatrix<Scalar>& M, ControlProposal<Scalar>& p) const noexcept {
    const Options& o = this->options_;
    const L sigma = L::load(o.lambda_per_s) * (L::load(ref.theta) - L::load(x.theta)) +
                    (L::load(ref.omega) - L::load(x.omega));  // eq. (5)
    const L u_eq_hat = L::constant(pole_) * L::load(this->u_eq_hat_) +
                       L::constant(Scalar(1) - pole_) * L::load(this->u_);  // eq. (15)
    const L v = L::load(o.gamma_per_s) * sigma;
    const L col0 = L::load(M.col(0)), col1 = L::load(M.col(1)), col2 = L::load(M.col(2));
    const L u = u_eq_hat + productRowSum(col0 * v.template broadcast<0>(), col1 * v.template broadcast<1>(),
                                         col2 * v.template broadcast<2>());  // eq. (16)
    sigma.store(p.sigma);
    u_eq_hat.store(p.u_eq_hat);
    u.store(p.u);
  }
#endif

  // No accept(): the filter's state is u_eq_hat_ and u_ themselves.

  Scalar pole_;
};

}  // namespace fingersmc
