// SPDX-License-Identifier: BSD-3-Clause
// Baseline: computed-torque (inverse dynamics) control with a PD outer
// loop, on the same interface as the paper's sliding-mode controller.
#pragma once

#include <cstdint>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/safety.hpp"
#include "fingersmc/tendons.hpp"

namespace fingersmc {

/// Computed-torque controller, one call of step() per sample:
///   v_k = th_r'' + Kd e'_k + Kp e_k,  e = th_r - th
///   u_k = M(th_k) v_k + C(th_k, th'_k) + G(th_k)
/// with M, C, G from the controller's own model. With a perfect model the
/// error obeys e'' + Kd e' + Kp e = 0 per joint (between samples).
/// Constant time, no heap, no exceptions, no virtual calls.
template <class Scalar>
class ComputedTorqueController {
 public:
  struct Options {
    /// Kp: stiffness of the error dynamics [1/s^2]. Default Lambda Gamma of
    /// the paper controller's defaults, (50 * 200, 50 * 400, 50 * 600):
    /// the error poles are then -50 and -Gamma_i 1/s, those of the
    /// sliding-mode controller with a perfect u_eq (sigma' = -Gamma sigma,
    /// e' = -Lambda e + sigma), so the two compare at equal bandwidth.
    JointVector<Scalar> kp_per_s2 = JointVector<Scalar>(Scalar(10000), Scalar(20000), Scalar(30000));
    /// Kd: damping of the error dynamics [1/s]. Default Lambda + Gamma_i =
    /// (250, 450, 650) (see kp_per_s2).
    JointVector<Scalar> kd_per_s = JointVector<Scalar>(Scalar(250), Scalar(450), Scalar(650));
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
    ValidationReport r;
    for (int i = 0; i < kJoints; ++i) {
      if (!isfinite(o.kp_per_s2(i)) || !(o.kp_per_s2(i) > Scalar(0)))
        r.add("kp_per_s2", i, "must be positive and finite", static_cast<double>(o.kp_per_s2(i)));
      if (!isfinite(o.kd_per_s(i)) || !(o.kd_per_s(i) > Scalar(0)))
        r.add("kd_per_s", i, "must be positive and finite", static_cast<double>(o.kd_per_s(i)));
    }
    if (!isfinite(o.dt_s) || !(o.dt_s > Scalar(0)))
      r.add("dt_s", -1, "must be positive and finite", static_cast<double>(o.dt_s));
    r.append(fingersmc::validate(o.model));
    r.append(fingersmc::validate(o.safety));
    r.append(fingersmc::validate(o.allocation));
    return r;
  }

  ComputedTorqueController() noexcept : ComputedTorqueController(Options{}) {}

  /// Takes the options as given; call validate(options) first when they
  /// come from outside (invalid options give a controller that faults).
  explicit ComputedTorqueController(const Options& options) noexcept
      : options_(options), model_(options.model), valid_(validate(options).ok()) {}

  const Options& options() const noexcept { return options_; }
  const Model<Scalar>& model() const noexcept { return model_; }

  /// Starts a run at tick 0; the held output starts at G(theta0).
  void reset(const JointVector<Scalar>& theta0) noexcept {
    u_ = theta0.allFinite() ? gravityVector(model_, Trig<Scalar>(theta0)) : JointVector<Scalar>::Zero();
    u_ff_ = u_;
    pd_.setZero();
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

  /// The PD acceleration Kd e'_k + Kp e_k of the last step [rad/s^2]: the
  /// feedback part of v_k. It is not a sliding variable (there is none
  /// here) but plays its role in a log: zero when tracking is perfect.
  const JointVector<Scalar>& sigma() const noexcept { return pd_; }
  /// The model feed-forward M th_r'' + C + G of the last step [N m], the
  /// counterpart of the equivalent control: u_k minus the PD part.
  const JointVector<Scalar>& uEqHat() const noexcept { return u_ff_; }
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
    const JointVector<Scalar> pd = options_.kd_per_s.cwiseProduct(ref.omega - x.omega) +
                                   options_.kp_per_s2.cwiseProduct(ref.theta - x.theta);
    const JointMatrix<Scalar> M = massMatrix(model_, t);
    const JointVector<Scalar> u_ff =
        M * ref.alpha + coriolisVector(model_, t, x.omega) + gravityVector(model_, t);
    JointVector<Scalar> u = u_ff + M * pd;
    if (!u.allFinite()) {
      fault_ = true;
      ++fault_count_;
      status_ = Status::non_finite;
      return;
    }
    status_ = detail::clampTorque(options_.safety, u);
    fault_ = false;
    pd_ = pd;
    u_ff_ = u_ff;
    u_ = u;
  }

  Options options_;
  Model<Scalar> model_;
  bool valid_ = false;
  JointVector<Scalar> pd_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_ff_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_ = JointVector<Scalar>::Zero();
  std::uint32_t tick_ = 0;
  std::uint32_t fault_count_ = 0;
  bool fault_ = false;
  bool started_ = false;
  Status status_ = Status::ok;
  Status allocation_status_ = Status::ok;
};

}  // namespace fingersmc
