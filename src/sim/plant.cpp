// SPDX-License-Identifier: BSD-3-Clause
// The plant: paper eq. (1) with the PIP Coulomb friction of paper eq. (17)
// and the stick-slip rules of spec 3. The sampled input is held constant;
// the integrator is restarted at every sample, at t_fault and at every
// stick/slip event, so no discontinuity is ever stepped over. The
// equations are in plant_dynamics.hpp, the integrators behind the Stepper
// interface (stepper.hpp); this file decides the segments and the events.
#include "fingersmc/sim/plant.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "plant_dynamics.hpp"
#include "stepper.hpp"

namespace fingersmc::sim {

namespace {

template <class Enum, std::size_t N>
const char* nameOrUnknown(const std::array<NamedValue<Enum>, N>& table, Enum v) noexcept {
  const char* name = nameIn(table, v);
  return name != nullptr ? name : "unknown";
}

/// Every entry named (non-empty), and no value or name twice: a table
/// that fails this would make toString() or parse...() ambiguous.
template <class Enum, std::size_t N>
constexpr bool wellFormed(const std::array<NamedValue<Enum>, N>& table) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    if (table[i].name == nullptr || table[i].name[0] == '\0') return false;
    for (std::size_t j = i + 1; j < N; ++j) {
      if (table[j].name == nullptr || table[i].value == table[j].value ||
          std::string_view(table[i].name) == table[j].name)
        return false;
    }
  }
  return true;
}
static_assert(wellFormed(kIntegratorNames), "kIntegratorNames: an entry unnamed or given twice");
static_assert(wellFormed(kCvodeMethodNames), "kCvodeMethodNames: an entry unnamed or given twice");
static_assert(wellFormed(kFrictionModelNames), "kFrictionModelNames: an entry unnamed or given twice");
static_assert(wellFormed(kPipPhaseNames), "kPipPhaseNames: an entry unnamed or given twice");

}  // namespace

const char* toString(Integrator v) noexcept { return nameOrUnknown(kIntegratorNames, v); }
const char* toString(CvodeMethod v) noexcept { return nameOrUnknown(kCvodeMethodNames, v); }
const char* toString(FrictionModel v) noexcept { return nameOrUnknown(kFrictionModelNames, v); }
const char* toString(PipPhase v) noexcept { return nameOrUnknown(kPipPhaseNames, v); }

std::optional<Integrator> parseIntegrator(std::string_view name) noexcept {
  return valueIn(kIntegratorNames, name);
}
std::optional<CvodeMethod> parseCvodeMethod(std::string_view name) noexcept {
  return valueIn(kCvodeMethodNames, name);
}
std::optional<FrictionModel> parseFrictionModel(std::string_view name) noexcept {
  return valueIn(kFrictionModelNames, name);
}
std::optional<PipPhase> parsePipPhase(std::string_view name) noexcept {
  return valueIn(kPipPhaseNames, name);
}

ValidationReport PlantOptions::validate(const PlantOptions& o) {
  ValidationReport r;
  appendPrefixed(r, fingersmc::validate(o.params), "params.");
  // Tolerances below 1e-15 ask for more than double precision holds.
  if (!std::isfinite(o.rtol) || !(o.rtol >= 1e-15) || !(o.rtol < 1.0))
    r.add("rtol", -1, "must be in [1e-15, 1)", o.rtol);
  if (!std::isfinite(o.atol) || !(o.atol > 0.0)) r.add("atol", -1, "must be positive and finite", o.atol);
  if (o.max_steps_per_sample < 1)
    r.add("max_steps_per_sample", -1, "must be at least 1", static_cast<double>(o.max_steps_per_sample));
  // The report keeps the message pointer: a literal, checked against the bound.
  static_assert(kMaxErkFixedStepsPerSample == 100000, "update the message below");
  if (o.erk_fixed_steps_per_sample < 0 || o.erk_fixed_steps_per_sample > kMaxErkFixedStepsPerSample)
    r.add("erk_fixed_steps_per_sample", -1, "must be between 0 (adaptive) and 100000",
          static_cast<double>(o.erk_fixed_steps_per_sample));
  if (o.erk_fixed_steps_per_sample > o.max_steps_per_sample)
    r.add("erk_fixed_steps_per_sample", -1, "must not exceed max_steps_per_sample",
          static_cast<double>(o.erk_fixed_steps_per_sample));
  if (o.erk_fixed_steps_per_sample > 0 && o.integrator != Integrator::erk)
    r.add("erk_fixed_steps_per_sample", -1, "applies to the erk integrator only",
          static_cast<double>(o.erk_fixed_steps_per_sample));
  if (o.etd_steps_per_sample < 1 || o.etd_steps_per_sample > kMaxErkFixedStepsPerSample)
    r.add("etd_steps_per_sample", -1, "must be between 1 and 100000",
          static_cast<double>(o.etd_steps_per_sample));
  if (o.integrator == Integrator::etd && o.etd_steps_per_sample > o.max_steps_per_sample)
    r.add("etd_steps_per_sample", -1, "must not exceed max_steps_per_sample",
          static_cast<double>(o.etd_steps_per_sample));
  if (!std::isfinite(o.fault.mu_Nm) || o.fault.mu_Nm < 0.0)
    r.add("fault.mu_Nm", -1, "must be finite and not negative", o.fault.mu_Nm);
  if (!std::isfinite(o.fault.time_s)) r.add("fault.time_s", -1, "must be finite", o.fault.time_s);
  if (!std::isfinite(o.fault.tanh_rate_scale_rad_s) || !(o.fault.tanh_rate_scale_rad_s > 0.0))
    r.add("fault.tanh_rate_scale_rad_s", -1, "must be positive and finite", o.fault.tanh_rate_scale_rad_s);
  return r;
}

namespace {

constexpr int kMaxEventsPerSample = 64;  // more is chattering: an error, not a result

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string stateText(const JointState<double>& x) {
  return "theta = [" + num(x.theta(0)) + ", " + num(x.theta(1)) + ", " + num(x.theta(2)) +
         "] rad, omega = [" + num(x.omega(0)) + ", " + num(x.omega(1)) + ", " + num(x.omega(2)) + "] rad/s";
}

}  // namespace

struct Plant::Impl {
  PlantOptions opt;
  detail::PlantDynamics dyn;  // u, phase and sliding sign of the current segment
  std::unique_ptr<detail::Stepper> stepper;

  JointState<double> state{};
  double t = 0.0;
  double step_hint = 0.0;  // last step of the previous segment; 0: none since reset()
  double dt_sample = 0.0;  // length of the current sample interval
  SolverStats stats{};
  double last_event_t = std::numeric_limits<double>::quiet_NaN();

  explicit Impl(const PlantOptions& o) : opt(o), dyn(o) {
    try {
      stepper = detail::makeStepper(o, dyn);
    } catch (const detail::StepperCallError& e) {
      fail(e.call, e.flag);
    }
  }

  [[noreturn]] void fail(const char* what, int flag) const {
    throw SimulationError(
        std::string("fingersmc::sim::Plant: ") + what + " failed (flag " + std::to_string(flag) + ")", what,
        t, state);
  }

  void enterPhaseAtBoundary() {
    const PipPhase before = dyn.phase;
    dyn.classify(t, state, dyn.u, dyn.phase, dyn.slide_sign);
    if (dyn.phase == PipPhase::stuck) state.omega(1) = 0.0;
    if (before != PipPhase::stuck && dyn.phase == PipPhase::stuck) ++stats.stick_events;
    if (before == PipPhase::stuck && dyn.phase == PipPhase::sliding) ++stats.slip_events;
  }

  void loadY() noexcept {
    double* yd = stepper->state();
    for (int i = 0; i < kJoints; ++i) {
      yd[i] = state.theta(i);
      yd[kJoints + i] = state.omega(i);
    }
  }
  void storeY() noexcept {
    const double* yd = stepper->state();
    for (int i = 0; i < kJoints; ++i) {
      state.theta(i) = yd[i];
      state.omega(i) = yd[kJoints + i];
    }
    if (dyn.phase == PipPhase::stuck) state.omega(1) = 0.0;
  }

  /// (Re)starts the stepper at (t, state) towards t_stop.
  void restart(double t_stop) {
    loadY();
    detail::SegmentRequest r;
    r.t0_s = t;
    r.t_stop_s = t_stop;
    r.dt_sample_s = dt_sample;
    r.roots = dyn.rootSetup();
    r.previous_step_s = step_hint;
    stepper->restart(r);
    ++stats.restarts;
  }

  /// Adds the counters of the run since the last restart; returns its steps.
  long collectStats() {
    const detail::SegmentCounters c = stepper->counters();
    stats.steps += c.steps;
    stats.rhs_evals += c.rhs_evals;
    stats.error_test_failures += c.error_test_failures;
    stats.nonlinear_failures += c.nonlinear_failures;
    stats.jacobian_evals += c.jacobian_evals;
    if (c.adaptive_after_fast) ++stats.adaptive_segments;
    if (c.steps > 0 && std::isfinite(c.last_step_s) && c.last_step_s > 0.0) step_hint = c.last_step_s;
    return c.steps;
  }

  [[noreturn]] void integratorFailure(double t_reached) {
    const std::string name = stepper->flagName();
    const double t_fail = std::isfinite(t_reached) ? t_reached : t;
    std::string msg = std::string(stepper->name()) + " failed at t = " + num(t_fail) + " s: " + name;
    if (!stepper->lastError().empty()) msg += " (" + stepper->lastError() + ")";
    msg += "; state at t = " + num(t) + " s: " + stateText(state);
    throw SimulationError(msg, name, t_fail, state);
  }

  /// A segment too short for the integrator ("tout too close to t0"): the
  /// state changes by O(eps), so one explicit Euler step is exact enough.
  void eulerStep(double t_stop) {
    loadY();
    double* y = stepper->state();
    double ydot[detail::kMaxStates];
    if (dyn.rhs(y, ydot) == 0) {
      const double h = t_stop - t;
      for (int i = 0; i < dyn.n; ++i) y[i] += h * ydot[i];
    }
    t = t_stop;
    storeY();
  }

  void requireFiniteState(double t_reached) const {
    const double* yd = stepper->state();
    for (int i = 0; i < dyn.n; ++i) {
      if (!std::isfinite(yd[i])) {
        throw SimulationError("fingersmc::sim::Plant: non-finite state at t = " + num(t_reached) +
                                  " s; last finite state at t = " + num(t) + " s: " + stateText(state),
                              "NON_FINITE_STATE", t_reached, state);
      }
    }
  }

  /// Guard against a silent failure of SUNDIALS 6.4: with a step that
  /// underflows (h = 0) CVode returns success at tout although its internal
  /// time never moved (its interpolation failed inside). Trust only an
  /// internal time that got to t_stop.
  void requireStopReached(double t_stop) {
    const double tcur = stepper->internalTime();
    const double slack = 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_stop));
    if (std::abs(tcur - t_stop) <= slack + 1e-9 * (t_stop - t)) return;
    std::string msg = std::string(stepper->name()) + " failed at t = " + num(tcur) +
                      " s: STOP_TIME_NOT_REACHED (it reported reaching t = " + num(t_stop) + " s";
    if (!stepper->lastWarning().empty()) msg += "; " + stepper->lastWarning();
    msg += "); state at t = " + num(t) + " s: " + stateText(state);
    throw SimulationError(msg, "STOP_TIME_NOT_REACHED", tcur, state);
  }

  /// Integrates from t to t_stop with the phase fixed between events.
  long integrateSegment(double t_stop, long steps_so_far, int& events) {
    long steps = 0;
    while (t < t_stop) {
      if (t_stop - t <= 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
        eulerStep(t_stop);
        break;
      }
      restart(t_stop);
      double tret = t;
      const detail::SegmentEnd end = stepper->advance(t_stop, tret);
      steps += collectStats();
      if (steps + steps_so_far > stats.max_steps_in_sample) stats.max_steps_in_sample = steps + steps_so_far;
      if (end == detail::SegmentEnd::failed) integratorFailure(tret);
      requireFiniteState(tret);
      if (end == detail::SegmentEnd::reached) {
        requireStopReached(t_stop);
        t = t_stop;  // exactly: the integrator stops (or interpolates) at t_stop
        storeY();
        break;
      }
      t = tret;
      last_event_t = t;
      storeY();
      handleRoot();
      if (++events > kMaxEventsPerSample) {
        throw SimulationError("fingersmc::sim::Plant: more than " + std::to_string(kMaxEventsPerSample) +
                                  " stick/slip events in one sample at t = " + num(t) +
                                  " s (chattering); state: " + stateText(state),
                              "EVENT_LIMIT", t, state);
      }
    }
    return steps;
  }

  void handleRoot() {
    int found[detail::kRoots] = {0, 0};
    stepper->rootsFound(found);
    ++stats.root_events;
    if (dyn.phase == PipPhase::sliding) {
      if (found[0] == 0) return;
      // th2' reached zero (spec 3): stick if the holding torque is within mu.
      state.omega(1) = 0.0;
      const double f = dyn.holdingTorque(state.theta, state.omega, dyn.u);
      if (std::abs(f) <= opt.fault.mu_Nm) {
        dyn.phase = PipPhase::stuck;
        ++stats.stick_events;
      } else {
        dyn.slide_sign = f > 0.0 ? -1.0 : 1.0;  // reversal without sticking
      }
    } else if (dyn.phase == PipPhase::stuck) {
      // Breakaway: |f| reached mu; the joint slides towards the sign of -f.
      dyn.phase = PipPhase::sliding;
      dyn.slide_sign = found[0] != 0 ? -1.0 : 1.0;  // f = +mu: towards -; f = -mu: towards +
      state.omega(1) = 0.0;
      ++stats.slip_events;
    }
  }

  void advance(double t_next, const JointVector<double>& input) {
    if (!std::isfinite(t_next) || !(t_next > t)) {
      throw std::invalid_argument("fingersmc::sim::Plant::advance: t_next_s = " + num(t_next) +
                                  " must be finite and after time() = " + num(t));
    }
    if (!input.allFinite()) {
      throw std::invalid_argument("fingersmc::sim::Plant::advance: input torque u is not finite at t = " +
                                  num(t));
    }
    dyn.u = input;
    dt_sample = t_next - t;
    ++stats.samples;
    enterPhaseAtBoundary();  // spec 3: a new u may stick or free the PIP
    long steps = 0;
    int events = 0;
    try {
      while (t < t_next) {
        double t_stop = t_next;
        const bool fault_inside = opt.fault.enabled && t < opt.fault.time_s && opt.fault.time_s < t_next;
        if (fault_inside) t_stop = opt.fault.time_s;
        steps += integrateSegment(t_stop, steps, events);
        if (fault_inside) enterPhaseAtBoundary();  // the fault switches on at t_fault
      }
    } catch (const detail::StepperCallError& e) {
      fail(e.call, e.flag);
    }
  }

  void reset(const JointState<double>& x0, double t0) {
    if (!x0.theta.allFinite() || !x0.omega.allFinite() || !std::isfinite(t0)) {
      throw std::invalid_argument("fingersmc::sim::Plant::reset: the initial state and time must be finite");
    }
    state = x0;
    t = t0;
    dyn.u.setZero();
    dyn.phase = PipPhase::no_fault;
    dyn.slide_sign = 1.0;
    step_hint = 0.0;
    stats = SolverStats{};
    last_event_t = std::numeric_limits<double>::quiet_NaN();
    stepper->clear();
  }
};

Plant::Plant(const PlantOptions& options) {
  const ValidationReport r = PlantOptions::validate(options);
  if (!r.ok()) throw std::invalid_argument("invalid plant options: " + describe(r));
  impl_ = std::make_unique<Impl>(options);
}
Plant::~Plant() = default;
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;

const PlantOptions& Plant::options() const noexcept { return impl_->opt; }
void Plant::reset(const JointState<double>& x0, double t0_s) { impl_->reset(x0, t0_s); }
void Plant::advance(double t_next_s, const JointVector<double>& u) { impl_->advance(t_next_s, u); }
const JointState<double>& Plant::state() const noexcept { return impl_->state; }
double Plant::time() const noexcept { return impl_->t; }
double Plant::faultTorque() const noexcept {
  const detail::PlantDynamics& d = impl_->dyn;
  return d.faultTorqueIn(d.phase, d.slide_sign, impl_->state.theta, impl_->state.omega, d.u);
}
double Plant::faultTorque(const JointVector<double>& u) const noexcept {
  const Impl& m = *impl_;
  PipPhase ph = m.dyn.phase;
  double sign = m.dyn.slide_sign;
  m.dyn.classify(m.t, m.state, u, ph, sign);
  return m.dyn.faultTorqueIn(ph, sign, m.state.theta, m.state.omega, u);
}
double Plant::lastEventTime() const noexcept { return impl_->last_event_t; }
bool Plant::stuck() const noexcept { return impl_->dyn.phase == PipPhase::stuck; }
PipPhase Plant::phase() const noexcept { return impl_->dyn.phase; }
const SolverStats& Plant::stats() const noexcept { return impl_->stats; }
EnergyAccount Plant::energy() const noexcept {
  const Impl& m = *impl_;
  EnergyAccount e;
  if (m.dyn.n > detail::kStates) {
    const double* yd = m.stepper->state();
    e.input_work_J = yd[6];
    e.viscous_loss_J = yd[7];
    e.fault_work_J = yd[8];
  }
  return e;
}

}  // namespace fingersmc::sim
