// SPDX-License-Identifier: BSD-3-Clause
// Baseline: sliding-mode control with the equivalent control computed from
// the controller's model (paper eqs. (12)-(14)) and a boundary layer in
// place of the paper's filter (eq. (15)).
#pragma once

#include <cstdint>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/safety.hpp"
#include "fingersmc/tendons.hpp"

namespace fingersmc {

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
class ModelSlidingModeController {
 public:
  struct Options {
    /// Lambda: sliding-surface slopes [1/s]. Default 50 on every joint, as
    /// the paper's controller (spec 7).
    JointVector<Scalar> lambda_per_s = JointVector<Scalar>::Constant(Scalar(50));
    /// Gamma: reaching gains inside the boundary layer [1/s]. Default
    /// (200, 400, 600), paper Table 2.
    JointVector<Scalar> gamma_per_s = JointVector<Scalar>(Scalar(200), Scalar(400), Scalar(600));
    /// Phi: boundary-layer widths on sigma [rad/s]. Default 5 rad/s per
    /// joint, so that the layer is not left in the paper scenario (the
    /// start transient gives |sigma_PIP| = 1.06 rad/s, the PIP fault about
    /// 2.4 rad/s) and the cap Gamma phi = 1000..3000 rad/s^2 only bounds
    /// the torque of large errors. +inf: no saturation.
    JointVector<Scalar> boundary_layer_rad_s = JointVector<Scalar>::Constant(Scalar(5));
    /// Sampling time [s]. Default 1 ms (1 kHz, spec 7).
    Scalar dt_s = Scalar(0.001);
    /// The model the controller believes in (for M, C and G).
    Params<Scalar> model{};
    /// Measurement plausibility bounds and output limits.
    SafetyLimits<Scalar> safety{};
    /// Tendon allocation used by the step() overload that returns forces.
    AllocationOptions<Scalar> allocation{};
  };

  /// Reports each bad option by name.
  static ValidationReport validate(const Options& o) noexcept {
    using std::isfinite;
    using std::isnan;
    ValidationReport r;
    for (int i = 0; i < kJoints; ++i) {
      if (!isfinite(o.lambda_per_s(i)) || !(o.lambda_per_s(i) > Scalar(0)))
        r.add("lambda_per_s", i, "must be positive and finite", static_cast<double>(o.lambda_per_s(i)));
      if (!isfinite(o.gamma_per_s(i)) || !(o.gamma_per_s(i) > Scalar(0)))
        r.add("gamma_per_s", i, "must be positive and finite", static_cast<double>(o.gamma_per_s(i)));
      if (isnan(o.boundary_layer_rad_s(i)) || !(o.boundary_layer_rad_s(i) > Scalar(0)))
        r.add("boundary_layer_rad_s", i, "must be positive (infinity for none)",
              static_cast<double>(o.boundary_layer_rad_s(i)));
    }
    if (!isfinite(o.dt_s) || !(o.dt_s > Scalar(0)))
      r.add("dt_s", -1, "must be positive and finite", static_cast<double>(o.dt_s));
    r.append(fingersmc::validate(o.model));
    r.append(fingersmc::validate(o.safety));
    r.append(fingersmc::validate(o.allocation));
    return r;
  }

  ModelSlidingModeController() noexcept : ModelSlidingModeController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  explicit ModelSlidingModeController(const Options& options) noexcept
      : options_(options), model_(options.model), valid_(validate(options).ok()) {}

  const Options& options() const noexcept { return options_; }
  const Model<Scalar>& model() const noexcept { return model_; }

  /// Starts a run at tick 0. The held output (what a fault at the first
  /// step returns) starts at G(theta0) of the model: the finger holding
  /// itself against gravity.
  void reset(const JointVector<Scalar>& theta0) noexcept {
    u_ = theta0.allFinite() ? gravityVector(model_, Trig<Scalar>(theta0)) : JointVector<Scalar>::Zero();
    u_eq_ = u_;
    sigma_.setZero();
    tick_ = 0;
    fault_ = false;
    fault_count_ = 0;
    status_ = Status::ok;
    started_ = true;
  }

  /// One sample: the measured state and the reference at t_k in, u_k out.
  /// A NaN, infinite or absurd input holds the previous output and raises
  /// fault().
  JointVector<Scalar> step(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref) noexcept {
    const Trig<Scalar> t(x.theta);
    stepWithTrig(x, ref, t);
    return u_;
  }

  /// step() that also turns u_k into pull-only tendon forces, sharing the
  /// sines and cosines; on a fault the forces hold the pretension.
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
  /// The computed equivalent control u_eq_k of the last step [N m].
  const JointVector<Scalar>& uEqHat() const noexcept { return u_eq_; }
  /// u_k of the last step [N m].
  const JointVector<Scalar>& u() const noexcept { return u_; }
  /// True when the last step faulted (bad input or invalid options).
  bool fault() const noexcept { return fault_; }
  /// Number of faulted steps since reset().
  std::uint32_t faultCount() const noexcept { return fault_count_; }
  /// Status of the last step: ok, clipped, non_finite or invalid_argument.
  Status status() const noexcept { return status_; }
  /// Status of the last tendon allocation.
  Status allocationStatus() const noexcept { return allocation_status_; }
  /// Number of steps taken since reset(): the sample index k of the next step.
  std::uint32_t tick() const noexcept { return tick_; }

 private:
  void stepWithTrig(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref,
                    const Trig<Scalar>& t) noexcept {
    if (!started_) reset(x.theta.allFinite() ? x.theta : JointVector<Scalar>::Zero());
    ++tick_;
    if (!valid_ || !detail::plausible(options_.safety, x, ref)) {
      fault_ = true;
      ++fault_count_;
      status_ = valid_ ? Status::non_finite : Status::invalid_argument;
      if (!valid_) u_.setZero();
      return;
    }
    const JointVector<Scalar> e = ref.theta - x.theta;
    const JointVector<Scalar> de = ref.omega - x.omega;
    const JointVector<Scalar> sigma = options_.lambda_per_s.cwiseProduct(e) + de;  // eq. (5)
    const JointMatrix<Scalar> M = massMatrix(model_, t);
    const JointVector<Scalar> u_eq = M * (ref.alpha + options_.lambda_per_s.cwiseProduct(de)) +
                                     coriolisVector(model_, t, x.omega) +
                                     gravityVector(model_, t);  // eq. (12)
    // Phi sat(sigma / Phi) = clamp(sigma, -Phi, Phi); exact for Phi = inf.
    const JointVector<Scalar> layer = options_.boundary_layer_rad_s;
    const JointVector<Scalar> s_sat = sigma.cwiseMin(layer).cwiseMax(-layer);
    JointVector<Scalar> u = u_eq + M * options_.gamma_per_s.cwiseProduct(s_sat);  // eq. (14)
    if (!u.allFinite()) {
      fault_ = true;
      ++fault_count_;
      status_ = Status::non_finite;
      return;
    }
    status_ = detail::clampTorque(options_.safety, u);
    fault_ = false;
    sigma_ = sigma;
    u_eq_ = u_eq;
    u_ = u;
  }

  Options options_;
  Model<Scalar> model_;
  bool valid_ = false;
  JointVector<Scalar> sigma_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_eq_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_ = JointVector<Scalar>::Zero();
  std::uint32_t tick_ = 0;
  std::uint32_t fault_count_ = 0;
  bool fault_ = false;
  bool started_ = false;
  Status status_ = Status::ok;
  Status allocation_status_ = Status::ok;
};

}  // namespace fingersmc
