// SPDX-License-Identifier: BSD-3-Clause
// What the four controllers of the library share: the guard of the control
// path (implausible input holds the last output and raises the fault flag),
// the torque limits, the sample count, the step that also allocates tendon
// forces, and the accessors a log reads. Static polymorphism (CRTP): no
// virtual calls, no heap.
#pragma once

#include <cstdint>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/safety.hpp"
#include "fingersmc/tendons.hpp"

namespace fingersmc {

/// The options every controller has; each controller's Options derives
/// from it and adds its gains.
template <class Scalar>
struct ControllerOptions {
  /// Sampling time [s]. Default 1 ms (1 kHz, spec 7).
  Scalar dt_s = Scalar(0.001);
  /// The model the controller believes in (it may differ from the plant);
  /// each controller says which of M, C and G it takes from it.
  Params<Scalar> model{};
  /// Measurement plausibility bounds and output limits.
  SafetyLimits<Scalar> safety{};
  /// Tendon allocation used by the step() overload that returns forces.
  AllocationOptions<Scalar> allocation{};
};

/// What a controller proposes for one sample, before the torque limits.
template <class Scalar>
struct ControlProposal {
  JointVector<Scalar> u;         ///< the torque u_k [N m]
  JointVector<Scalar> sigma;     ///< the controller's error signal (sigma_k for the SMCs)
  JointVector<Scalar> u_eq_hat;  ///< its (estimated or computed) equivalent / feed-forward torque [N m]
};

/// The shared interface, options and guard of the controllers. `Options`
/// is the controller's options, derived from ControllerOptions<Scalar>.
/// `Derived` provides (the hooks private, befriending this class):
///   - `static void validateGains(const Options&, ValidationReport&)`: the
///     checks of its own options (validate() adds those of
///     ControllerOptions);
///   - optionally `void start(const JointVector<Scalar>& theta0,
///                 JointVector<Scalar>& u0, JointVector<Scalar>& u_eq_hat0)`:
///     reset its own state and give the held output and u_eq_hat at tick 0;
///     without one both start at holdingTorque(theta0);
///   - `using StepTrig = ...`: Trig<Scalar>, or RelativeTrig<Scalar> when the
///     controller needs no gravity on the control path (one sin/cos pair
///     fewer per step);
///   - `void propose(const JointState<Scalar>&, const ReferenceSample<Scalar>&,
///                   const StepTrig&, ControlProposal<Scalar>&)`: compute
///     u_k without committing any state;
///   - optionally `void accept(const JointVector<Scalar>& demand,
///                  ControlProposal<Scalar>&, Status& status)`: commit its
///     own state once the limited torque is known (it may revise the
///     proposal, e.g. anti-windup); without one nothing is committed.
template <class Derived, class Scalar, class Options>
class ControllerBase {
 public:
  /// Reports each bad option by name (fields of model, safety and
  /// allocation are reported with their own names), the controller's own
  /// options first, joint by joint.
  static ValidationReport validate(const Options& o) noexcept {
    ValidationReport r;
    Derived::validateGains(o, r);
    checkPositiveFinite(r, "dt_s", o.dt_s);
    r.append(fingersmc::validate(o.model));
    r.append(fingersmc::validate(o.safety));
    r.append(fingersmc::validate(o.allocation));
    return r;
  }

  /// The options as given at construction.
  const Options& options() const noexcept { return options_; }
  /// The model the controller believes in (may differ from the plant).
  const Model<Scalar>& model() const noexcept { return model_; }

  /// Starts a run at tick 0 from the measured initial angles.
  void reset(const JointVector<Scalar>& theta0) noexcept {
    derived().start(theta0, u_, u_eq_hat_);
    sigma_.setZero();
    tick_ = 0;
    fault_count_ = 0;
    fault_ = false;
    status_ = Status::ok;
    allocation_status_ = Status::ok;
    started_ = true;
  }

  /// One sample: the measured state at t_k and the reference at t_k in,
  /// the torque u_k to hold over [t_k, t_k+1) out. A NaN, infinite or
  /// absurd input holds the previous output, leaves the controller's state
  /// untouched and raises fault().
  FINGERSMC_LANES_FLATTEN JointVector<Scalar> step(const JointState<Scalar>& x,
                                                   const ReferenceSample<Scalar>& ref) noexcept {
    stepWithTrig(x, ref, typename Derived::StepTrig(x.theta));
    return u_;
  }

  /// step() that also turns u_k into pull-only tendon forces, sharing the
  /// sines and cosines between the controller's M(th) and R(th). On a
  /// fault the forces hold the pretension.
  FINGERSMC_LANES_FLATTEN JointVector<Scalar> step(const JointState<Scalar>& x,
                                                   const ReferenceSample<Scalar>& ref,
                                                   TendonForces<Scalar>& forces) noexcept {
    const typename Derived::StepTrig t(x.theta);
    stepWithTrig(x, ref, t);
    const AllocationOptions<Scalar>& allocation = options_.allocation;
    if (fault_) {
      forces.flexor.setConstant(allocation.pretension_N);
      forces.extensor.setConstant(allocation.pretension_N);
      allocation_status_ = Status::non_finite;
    } else {
      allocation_status_ = allocateTendonForces(tendonMap(model_, t), u_, allocation, forces);
    }
    return u_;
  }

  /// The error signal of the last step (see each controller for its meaning).
  const JointVector<Scalar>& sigma() const noexcept { return sigma_; }
  /// The equivalent-control (or feed-forward) torque of the last step [N m].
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
  /// Number of steps taken since reset(): the sample index k of the next
  /// step (sample times are k dt from this integer, never accumulated).
  std::uint32_t tick() const noexcept { return tick_; }

 protected:
  /// Takes the options as given; invalid options give a controller that
  /// faults on every step.
  explicit ControllerBase(const Options& options) noexcept
      : model_(options.model), valid_(validate(options).ok()), options_(options) {}

  /// G(theta0) of the controller's model, the torque that holds the finger
  /// at rest against gravity (zero for a non-finite theta0): where the
  /// controllers start their held output.
  JointVector<Scalar> holdingTorque(const JointVector<Scalar>& theta0) const noexcept {
    return theta0.allFinite() ? gravityVector(model_, Trig<Scalar>(theta0)) : JointVector<Scalar>::Zero();
  }

  /// The start() hook of a controller that keeps no state beyond u_eq_hat_
  /// and u_: both start at the holding torque.
  void start(const JointVector<Scalar>& theta0, JointVector<Scalar>& u0,
             JointVector<Scalar>& u_eq_hat0) noexcept {
    u0 = holdingTorque(theta0);
    u_eq_hat0 = u0;
  }

  /// The accept() hook of a controller that keeps no state beyond u_eq_hat_
  /// and u_.
  void accept(const JointVector<Scalar>&, ControlProposal<Scalar>&, Status&) noexcept {}

  Model<Scalar> model_;
  bool valid_ = false;
  Options options_;
  JointVector<Scalar> sigma_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_eq_hat_ = JointVector<Scalar>::Zero();
  JointVector<Scalar> u_ = JointVector<Scalar>::Zero();  // u_{k-1} before a step, u_k after

 private:
  Derived& derived() noexcept { return static_cast<Derived&>(*this); }

  // A step() before any reset() starts the run from its measured angles.
  // Cold and out of line: it runs once, and step() is flattened.
  FINGERSMC_LANES_COLD void startLazily(const JointVector<Scalar>& theta) noexcept {
    reset(theta.allFinite() ? theta : JointVector<Scalar>::Zero());
  }

  void fail(Status why) noexcept {
    fault_ = true;
    ++fault_count_;
    status_ = why;
  }

  // The body of both step()s, which are flattened where the build has
  // SIMD lanes (trig.hpp): otherwise GCC keeps it, the sin/cos
  // kernel and M(th) out of line, and the Trig goes through memory.
  template <class StepTrig>
  void stepWithTrig(const JointState<Scalar>& x, const ReferenceSample<Scalar>& ref,
                    const StepTrig& t) noexcept {
    if (!started_) startLazily(x.theta);
    ++tick_;
    if (!valid_) {
      u_.setZero();
      fail(Status::invalid_argument);
      return;
    }
    if (!detail::plausible(options_.safety, x, ref)) {
      fail(Status::non_finite);
      return;
    }
    ControlProposal<Scalar> p;
    derived().propose(x, ref, t, p);
    if (!detail::allFinite(p.u)) {
      fail(Status::non_finite);
      return;
    }
    const JointVector<Scalar> demand = p.u;
    Status status = detail::clampTorque(options_.safety, p.u);
    derived().accept(demand, p, status);
    status_ = status;
    fault_ = false;
    sigma_ = p.sigma;
    u_eq_hat_ = p.u_eq_hat;
    u_ = p.u;
  }

  std::uint32_t tick_ = 0;
  std::uint32_t fault_count_ = 0;
  bool fault_ = false;
  bool started_ = false;
  Status status_ = Status::ok;
  Status allocation_status_ = Status::ok;
};

}  // namespace fingersmc
