// SPDX-License-Identifier: BSD-3-Clause
// fingersmc's own Dormand-Prince 5(4) loop (Integrator::erk): SUNDIALS'
// Butcher table stepped here on a fixed-size Eigen state, in one of two
// modes.
//
// Fixed (PlantOptions::erk_fixed_steps_per_sample = N > 0): N equal steps
// per sample, no error control. Adaptive (N = 0): steps controlled by the
// embedded 4th-order solution of the same table (its weights d) in the
// weighted RMS norm of SUNDIALS, weights 1 / (rtol |y| + atol) at the
// step's start, with the elementary controller h_new = h clamp(0.9
// err^(-1/5), 0.2, 5) (the error of the embedded pair is O(h^5); no
// growth in the step after a rejection); a rejected step is retried with
// the shorter one. A segment's first step is the one the controller
// proposed after the first step of the last segment
// (PlantOptions::erk_step_hint), capped to the sample interval, not a
// fresh estimate: the input jumps at every segment's start and excites
// the fast viscous mode, so the short steps that follow the jump suit the
// next start, while the long step a segment ends with was rejected there
// at nearly every sample. Each segment is split into equal steps no
// longer than the proposal, so that the last one ends exactly on t_stop
// without a sliver step.
//
// Both modes avoid ARKODE's per-step overhead (N_Vector kernels, the
// re-initialization at every sample) and allocate nothing after
// construction; ARKODE's ERKStep, which both replaced, cost several times
// as much per sample (figures: docs/performance.md, "Integrator settings:
// why the defaults" and "The own adaptive step").
//
// Events: located on the discrete solution of the step that crossed
// (discrete_events.hpp), each trial re-taking the step from its start with
// the shorter length; a trial costs the stages after the first.
#include <cstdio>  // FILE, used by arkode_butcher.h without including it

#include <arkode/arkode_butcher_erk.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "discrete_events.hpp"
#include "stage_trig.hpp"
#include "stepper.hpp"

namespace fingersmc::sim::detail {
namespace {

constexpr int kStages = 7;  // Dormand-Prince 5(4)
// The step-size controller (adaptive mode): safety factor, the exponent
// 1/(q+1) of the embedded order q = 4, and the bounds of one change.
constexpr double kSafety = 0.9;
constexpr double kErrorExponent = -0.2;
constexpr double kMinFactor = 0.2;
constexpr double kMaxFactor = 5.0;

using State = Eigen::Matrix<double, kPaddedStates, 1>;

/// The Dormand-Prince 5(4) table, copied out of SUNDIALS': the weights b
/// of the 5th-order solution and e = b - d, d those of the embedded 4th.
struct Tableau {
  double a[kStages][kStages] = {};
  double b[kStages] = {};
  double e[kStages] = {};
  double c[kStages] = {};
  bool fsal = false;  // last stage = f(y_new): reused as the next step's first

  Tableau() {
    ARKodeButcherTable t = ARKodeButcherTable_LoadERK(ARKODE_DORMAND_PRINCE_7_4_5);
    if (t == nullptr || t->stages != kStages || t->d == nullptr) {
      if (t != nullptr) ARKodeButcherTable_Free(t);
      throw StepperCallError{"ARKodeButcherTable_LoadERK", -1};
    }
    for (int i = 0; i < kStages; ++i) {
      for (int j = 0; j < kStages; ++j) a[i][j] = t->A[i][j];
      b[i] = t->b[i];
      e[i] = t->b[i] - t->d[i];
      c[i] = t->c[i];
    }
    ARKodeButcherTable_Free(t);
    fsal = c[kStages - 1] == 1.0;
    for (int j = 0; j < kStages; ++j) fsal = fsal && a[kStages - 1][j] == b[j];
  }
};

class OwnErkStepper final : public Stepper {
 public:
  OwnErkStepper(const PlantOptions& o, const PlantDynamics& dynamics)
      : dyn_(dynamics),
        steps_per_sample_(o.erk_fixed_steps_per_sample),
        rtol_(o.rtol),
        atol_(o.atol),
        max_attempts_(o.max_steps_per_sample),
        carry_step_(o.erk_step_hint) {
    tableau();  // loaded here, so that a failure is one of construction
    clear();
  }

  double* state() noexcept override { return y_.data(); }

  void clear() noexcept override {
    y_.setZero();
    for (State& k : k_) k.setZero();  // entries past dynamics.n stay 0
    first_valid_ = false;
    h_proposed_ = 0.0;
    h_first_next_ = 0.0;
    stage_trig_.clear();
    flag_name_.clear();
  }

  void restart(const SegmentRequest& r) override {
    t_ = r.t0_s;
    t0_ = r.t0_s;
    const double length = r.t_stop_s - r.t0_s;
    if (steps_per_sample_ > 0) {
      // Equal steps ending exactly at t_stop, none longer than dt / N.
      n_steps_ = equalSteps(length, r.dt_sample_s / steps_per_sample_);
      h_ = length / static_cast<double>(n_steps_);
    } else {
      h_max_ = r.dt_sample_s;
      h_proposed_ = carry_step_ ? std::min(h_first_next_, h_max_) : 0.0;
      rejected_ = false;
    }
    events_.start(r.roots);
    first_valid_ = false;  // the plant may have changed the state or the phase
    counters_ = SegmentCounters{};
  }

  SegmentEnd advance(double t_stop_s, double& t_reached_s) override {
    return steps_per_sample_ > 0 ? advanceFixed(t_stop_s, t_reached_s)
                                 : advanceAdaptive(t_stop_s, t_reached_s);
  }

  double internalTime() override { return t_; }

  void rootsFound(int (&found)[kRoots]) override { events_.found(found); }

  SegmentCounters counters() override { return counters_; }

  const char* name() const noexcept override {
    return steps_per_sample_ > 0 ? "fixed-step Dormand-Prince ERK" : "adaptive Dormand-Prince ERK";
  }
  std::string flagName() const override { return flag_name_; }
  const std::string& lastError() const noexcept override { return none_; }
  const std::string& lastWarning() const noexcept override { return none_; }

 private:
  static const Tableau& tableau() {
    static const Tableau t;
    return t;
  }

  SegmentEnd fail(double& t_reached_s, const char* flag) {
    flag_name_ = flag;
    t_reached_s = t_;
    return SegmentEnd::failed;
  }

  bool ensureFirstStage() {
    if (first_valid_) return true;
    ++counters_.rhs_evals;
    first_valid_ = dyn_.rhs(y_.data(), k_[0].data()) == 0;
    return first_valid_;
  }

  /// Moves to the step's end y_new_ at t_end (h long); FSAL reuses its last stage.
  void acceptStep(double h, double t_end) {
    ++counters_.steps;
    counters_.last_step_s = h;
    y_ = y_new_;
    t_ = t_end;
    first_valid_ = tableau().fsal;
    if (first_valid_) k_[0] = k_[kStages - 1];
  }

  /// After a step of length h into y_new_: whether a root function
  /// crossed in it (the event is then located into `event`); otherwise
  /// g_start moves on to the step's end.
  bool crossedInStep(double h, double* g_start, double& t_reached_s, SegmentEnd& event) {
    double g_end[kRoots];
    if (!events_.crossedInStep(dyn_, y_new_.data(), g_start, g_end)) return false;
    event = locateRoot(h, g_start, g_end, t_reached_s);
    return true;
  }

  SegmentEnd advanceFixed(double t_stop_s, double& t_reached_s) {
    double g_start[kRoots] = {0.0, 0.0};
    if (events_.watching()) dyn_.roots(y_.data(), g_start);
    for (long i = 0; i < n_steps_; ++i) {
      const double t_end = i + 1 == n_steps_ ? t_stop_s : t0_ + static_cast<double>(i + 1) * h_;
      const double h = t_end - t_;
      if (!ensureFirstStage() || !step(h, y_new_)) return fail(t_reached_s, "RK_RHSFUNC_FAIL");
      SegmentEnd event;
      if (crossedInStep(h, g_start, t_reached_s, event)) return event;
      acceptStep(h, t_end);
    }
    t_reached_s = t_;
    return SegmentEnd::reached;
  }

  /// The weighted RMS norm of w .* v over the plant's states, w the error
  /// weights of the step's start y_.
  double weightedRms(const State& v) const noexcept {
    double sum = 0.0;
    for (int i = 0; i < dyn_.n; ++i) {
      const double x = v[i] / (rtol_ * std::abs(y_[i]) + atol_);
      sum += x * x;
    }
    return std::sqrt(sum / dyn_.n);
  }

  /// The local error estimate of the step of length h just taken (the
  /// stages in k_): the weighted RMS norm of h sum_j (b_j - d_j) k_j.
  double errorNorm(double h) {
    const Tableau& tb = tableau();
    stage_.setZero();
    for (int j = 0; j < kStages; ++j)
      if (tb.e[j] != 0.0) stage_ += (h * tb.e[j]) * k_[j];
    return weightedRms(stage_);
  }

  /// A first step when none carries over: 0.01 |y| / |f| in the error
  /// weights' norm (Hairer, Norsett and Wanner's first guess), 1e-6 s
  /// when either is tiny, at most the segment.
  double initialStep(double length) const noexcept {
    const double d0 = weightedRms(y_), d1 = weightedRms(k_[0]);
    const double h0 = d0 < 1e-5 || d1 < 1e-5 ? 1e-6 : 0.01 * d0 / d1;
    return std::min(h0, length);
  }

  /// The factor of the next step after one with error norm err.
  double stepFactor(double err) const noexcept {
    if (!(err > 0.0)) return std::isnan(err) ? kMinFactor : kMaxFactor;
    return std::clamp(kSafety * std::pow(err, kErrorExponent), kMinFactor, kMaxFactor);
  }

  SegmentEnd advanceAdaptive(double t_stop_s, double& t_reached_s) {
    double g_start[kRoots] = {0.0, 0.0};
    if (events_.watching()) dyn_.roots(y_.data(), g_start);
    long attempts = 0;
    while (t_ < t_stop_s) {
      if (++attempts > max_attempts_) return fail(t_reached_s, "RK_TOO_MUCH_WORK");
      if (!ensureFirstStage()) return fail(t_reached_s, "RK_RHSFUNC_FAIL");
      const double remaining = t_stop_s - t_;
      if (!(h_proposed_ > 0.0)) h_proposed_ = initialStep(remaining);
      // Equal steps to t_stop, none longer than the proposal.
      const long n = equalSteps(remaining, h_proposed_);
      const double h = n == 1 ? remaining : remaining / static_cast<double>(n);
      const double t_end = n == 1 ? t_stop_s : t_ + h;
      if (!(h > 16.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_))))
        return fail(t_reached_s, "RK_STEP_TOO_SMALL");
      if (!step(h, y_new_)) return fail(t_reached_s, "RK_RHSFUNC_FAIL");
      const double err = errorNorm(h);
      const double factor = stepFactor(err);
      if (!(err <= 1.0)) {  // rejected (a NaN too): retry shorter
        ++counters_.error_test_failures;
        rejected_ = true;
        h_proposed_ = h * std::min(factor, 1.0);
        continue;
      }
      h_proposed_ = std::min(h * (rejected_ ? std::min(factor, 1.0) : factor), h_max_);
      rejected_ = false;
      if (t_ == t0_) h_first_next_ = h_proposed_;  // the segment's first step: the next one's start
      SegmentEnd event;
      if (crossedInStep(h, g_start, t_reached_s, event)) return event;
      acceptStep(h, t_end);
    }
    t_reached_s = t_;
    return SegmentEnd::reached;
  }

  /// One step of length h from y_ (k_[0] = f(y_) given) into out; the
  /// other stages into k_[1..]. False if a right-hand side failed.
  bool step(double h, State& out) {
    const Tableau& tb = tableau();
    stage_trig_.rebaseIfFar(y_.data());
    for (int i = 1; i < kStages; ++i) {
      stage_ = y_;
      for (int j = 0; j < i; ++j)
        if (tb.a[i][j] != 0.0) stage_ += (h * tb.a[i][j]) * k_[j];
      ++counters_.rhs_evals;
      if (dyn_.rhs(stage_.data(), k_[i].data(), stage_trig_.at(stage_.data())) != 0) return false;
    }
    if (tb.fsal) {
      out = stage_;  // the last stage's argument is y_new itself
    } else {
      out = y_;
      for (int j = 0; j < kStages; ++j) out += (h * tb.b[j]) * k_[j];
    }
    return true;  // a non-finite state is the plant's to report
  }

  /// The event in the step of length h from y_ that crossed (g0, g1: the
  /// root functions at its ends); the state is left just past it.
  SegmentEnd locateRoot(double h, const double* g0, const double* g1, double& t_reached_s) {
    const double s_event = events_.locate(dyn_, h, t_ + h, g0, g1, [this](double s) {
      return step(s, y_new_) ? y_new_.data() : static_cast<const double*>(nullptr);
    });
    if (std::isnan(s_event)) return fail(t_reached_s, "RK_RHSFUNC_FAIL");
    acceptStep(s_event, t_ + s_event);
    first_valid_ = false;  // the plant restarts at the event
    t_reached_s = t_;
    return SegmentEnd::root;
  }

  const PlantDynamics& dyn_;
  int steps_per_sample_;  // 0: adaptive
  double rtol_, atol_;
  long max_attempts_;  // steps and rejected steps per segment
  bool carry_step_;    // the proposal carries over to the next segment
  State y_ = State::Zero();
  State y_new_ = State::Zero();
  State stage_ = State::Zero();
  State k_[kStages];
  bool first_valid_ = false;  // k_[0] == f(y_)
  StageTrig stage_trig_;      // based near the step's start
  double t_ = 0.0, t0_ = 0.0, h_ = 0.0;
  long n_steps_ = 0;           // fixed mode: steps in the segment
  double h_proposed_ = 0.0;    // adaptive: the next step (0: none yet)
  double h_max_ = 0.0;         // adaptive: the longest step (the sample interval)
  double h_first_next_ = 0.0;  // adaptive: the next segment's first step (0: none yet)
  bool rejected_ = false;      // adaptive: the last try was rejected
  DiscreteEvents events_;
  SegmentCounters counters_{};
  std::string flag_name_;
  std::string none_;
};

}  // namespace

std::unique_ptr<Stepper> makeOwnErkStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  return std::make_unique<OwnErkStepper>(o, dynamics);
}

}  // namespace fingersmc::sim::detail
