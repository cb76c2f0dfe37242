// SPDX-License-Identifier: BSD-3-Clause
// The paper's sliding-mode controller (section 3, eqs. (5), (15), (16);
// spec 5): the equivalent control is not computed from a model but
// estimated by a first-order low-pass filter of the past control.
#pragma once

#include <cstdint>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/filter.hpp"
#include "fingersmc/safety.hpp"
#include "fingersmc/tendons.hpp"

namespace fingersmc {

/// How the filter state starts at reset (spec 7).
enum class FilterStart : std::uint8_t {
  gravity,  ///< u_eq_hat and u_{-1} start at G(th(0)) of the controller's model (default)
  zero,     ///< cold start: both start at 0
};

/// Fixed-step sliding-mode controller, one call of step() per sample:
///   sigma_k    = Lambda e_k + e'_k,  e = th_r - th           (paper eq. (5))
///   u_eq_hat_k = p u_eq_hat_{k-1} + (1 - p) u_{k-1}          (eq. (15), spec 5)
///   u_k        = u_eq_hat_k + M(th_k) Gamma sigma_k          (eq. (16))
/// with M from the controller's own model, which may differ from the plant.
/// Constant time, no heap, no exceptions, no virtual calls.
template <class Scalar>
class SlidingModeController {
 public:
  struct Options {
    /// Lambda: sliding-surface slopes [1/s]. Default 50 on every joint
    /// (spec 7; 100 is unstable at 1 kHz).
    JointVector<Scalar> lambda_per_s = JointVector<Scalar>::Constant(Scalar(50));
    /// Gamma: reaching gains [1/s]. Default (200, 400, 600), paper Table 2.
    JointVector<Scalar> gamma_per_s = JointVector<Scalar>(Scalar(200), Scalar(400), Scalar(600));
    /// T: time constant of the equivalent-control filter [s]. Default
    /// 1 ms (paper Table 2). 0 disables filtering (u_eq_hat_k = u_{k-1}).
    Scalar filter_tau_s = Scalar(0.001);
    /// Sampling time [s]. Default 1 ms (1 kHz, spec 7).
    Scalar dt_s = Scalar(0.001);
    /// Filter discretization. Default: exact zero-order hold (spec 5).
    FilterDiscretization discretization = FilterDiscretization::zero_order_hold;
    /// Filter start at reset(). Default: gravity (spec 7).
    FilterStart filter_start = FilterStart::gravity;
    /// The model the controller believes in (for M and the gravity start).
    Params<Scalar> model{};
    /// Measurement plausibility bounds and output limits.
    SafetyLimits<Scalar> safety{};
    /// Tendon allocation used by the step() overload that returns forces.
    AllocationOptions<Scalar> allocation{};
  };

  /// Reports each bad option by name (fields of model, safety and
  /// allocation are reported with their own names).
  static ValidationReport validate(const Options& o) noexcept {
    using std::isfinite;
    ValidationReport r;
    for (int i = 0; i < kJoints; ++i) {
      if (!isfinite(o.lambda_per_s(i)) || !(o.lambda_per_s(i) > Scalar(0)))
        r.add("lambda_per_s", i, "must be positive and finite", static_cast<double>(o.lambda_per_s(i)));
      if (!isfinite(o.gamma_per_s(i)) || !(o.gamma_per_s(i) > Scalar(0)))
        r.add("gamma_per_s", i, "must be positive and finite", static_cast<double>(o.gamma_per_s(i)));
    }
    if (!isfinite(o.dt_s) || !(o.dt_s > Scalar(0))) r.add("dt_s", -1, "must be positive and finite", static_cast<double>(o.dt_s));
    if (!isfinite(o.filter_tau_s) || o.filter_tau_s < Scalar(0))
      r.add("filter_tau_s", -1, "must be finite and not negative", static_cast<double>(o.filter_tau_s));
    r.append(fingersmc::validate(o.model));
    r.append(fingersmc::validate(o.safety));
    r.append(fingersmc::validate(o.allocation));
    return r;
  }

  /// A controller with the default options (the paper scenario).
  SlidingModeController() noexcept : SlidingModeController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  explicit SlidingModeController(const Options& options) noexcept
      : options_(options), model_(options.model), valid_(validate(options).ok()) {
    pole_ = fingersmc::filterPole<Scalar>(options_.discretization, options_.dt_s, options_.filter_tau_s);
  }

  const Options& options() const noexcept { return options_; }
  const Model<Scalar>& model() const noexcept { return model_; }

  /// Starts a run at tick 0 from the measured initial angles (used for the
  /// gravity start of the filter).
  void reset(const JointVector<Scalar>& theta0) noexcept {
    const JointVector<Scalar> start = options_.filter_start == FilterStart::gravity && theta0.allFinite()
                                          ? gravityVector(model_, Trig<Scalar>(theta0))
                                          : JointVector<Scalar>::Zero();
    u_eq_hat_ = start;
    u_ = start;
    sigma_.setZero();
    tick_ = 0;
    fault_ = false;
    fault_count_ = 0;
    status_ = Status::ok;
    started_ = true;
  }

  /// One sample: the measured state at t_k and the reference at t_k in,
  /// the torque u_k to hold over [t_k, t_k+1) out. A NaN, infinite or
  /// absurd input holds the previous output and raises fault().
  JointVector<Scalar> step(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref) noexcept {
    const Trig<Scalar> t(x.theta);
    stepWithTrig(x, ref, t);
    return u_;
  }

  /// step() that also turns u_k into pull-only tendon forces, sharing the
  /// sines and cosines between M(th) and R(th). On a fault the forces hold
  /// the pretension.
  JointVector<Scalar> step(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref,
                           TendonForces<Scalar>& forces) noexcept {
    const Trig<Scalar> t(x.theta);
    stepWithTrig(x, ref, t);
    if (fault_) {
      forces.flexor.setConstant(options_.allocation.pretension_N);
      forces.extensor.setConstant(options_.allocation.pretension_N);
      allocation_status_ = Status::non_finite;
    } else {
      allocation_status_ = allocateTendonForces(tendonMap(model_, t), u_, options_.allocation, forces);
    }
    return u_;
  }

  /// sigma_k of the last step [rad/s].
  const JointVector<Scalar>& sigma() const noexcept { return sigma_; }
  /// u_eq_hat_k of the last step [N m].
  const JointVector<Scalar>& uEqHat() const noexcept { return u_eq_hat_; }
  /// u_k of the last step [N m].
  const JointVector<Scalar>& u() const noexcept { return u_; }
  /// True when the last step faulted (bad input or invalid options).
  bool fault() const noexcept { return fault_; }
  /// Number of faulted steps since reset().
  std::uint32_t faultCount() const noexcept { return fault_count_; }
  /// Status of the last step: ok, clipped (torque limit), non_finite
  /// (input rejected) or invalid_argument (options did not validate).
  Status status() const noexcept { return status_; }
  /// Status of the last tendon allocation.
  Status allocationStatus() const noexcept { return allocation_status_; }
  /// Number of steps taken since reset(): the sample index k of the next step.
  std::uint32_t tick() const noexcept { return tick_; }
  /// The filter pole p (spec 5).
  Scalar filterPole() const noexcept { return pole_; }

 private:
  void stepWithTrig(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref, const Trig<Scalar>& t) noexcept {
    if (!started_) reset(x.theta.allFinite() ? x.theta : JointVector<Scalar>::Zero());
    ++tick_;
    if (!valid_ || !detail::plausible(options_.safety, x, ref)) {
      // Hold the last (finite) output and leave the filter untouched.
      fault_ = true;
      ++fault_count_;
      status_ = valid_ ? Status::non_finite : Status::invalid_argument;
      if (!valid_) u_.setZero();
      return;
    }
    const JointVector<Scalar> sigma = options_.lambda_per_s.cwiseProduct(ref.theta - x.theta) + (ref.omega - x.omega);
    const JointVector<Scalar> u_eq_hat = filterStep(pole_, u_eq_hat_, u_);  // eq. (15), spec 5
    JointVector<Scalar> u = u_eq_hat + massMatrix(model_, t) * options_.gamma_per_s.cwiseProduct(sigma);  // eq. (16)
    if (!u.allFinite()) {
      fault_ = true;
      ++fault_count_;
      status_ = Status::non_finite;
      return;
    }
    status_ = detail::clampTorque(options_.safety, u);
    fault_ = false;
    sigma_ = sigma;
    u_eq_hat_ = u_eq_hat;
    u_ = u;
  }

  Options options_;
  Model<Scalar> model_;
  bool valid_ = false;
  Scalar pole_ = Scalar(0);
  JointVector<Scalar> sigma_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_eq_hat_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_ = JointVector<Scalar>::Zero();  // u_{k-1} before a step, u_k after
  std::uint32_t tick_ = 0;
  std::uint32_t fault_count_ = 0;
  bool fault_ = false;
  bool started_ = false;
  Status status_ = Status::ok;
  Status allocation_status_ = Status::ok;
};

}  // namespace fingersmc
