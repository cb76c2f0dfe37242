// SPDX-License-Identifier: BSD-3-Clause
// The simulated finger (host only): paper eq. (1) integrated between
// control samples by SUNDIALS CVODE or by a Dormand-Prince loop of
// fingersmc's own (adaptive or fixed-step), with the PIP Coulomb friction
// fault of paper eq. (17) and real stick-slip (spec 3). SUNDIALS stays
// behind a pimpl: no SUNDIALS type appears in this header.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>

#include "fingersmc/params.hpp"
#include "fingersmc/sim/simulation_error.hpp"
#include "fingersmc/status.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc::sim {

/// An enumerator and its short stable name (for CLI flags, summaries and
/// config files). Each enum below has one table of these: toString() and
/// the parse functions are derived from it, and a CLI lists the choices by
/// iterating it.
template <class Enum>
struct NamedValue {
  Enum value;
  const char* name;
};

/// The name of v in a table, or nullptr when the table lacks it.
template <class Enum, std::size_t N>
constexpr const char* nameIn(const std::array<NamedValue<Enum>, N>& table, Enum v) noexcept {
  for (const NamedValue<Enum>& e : table)
    if (e.value == v) return e.name;
  return nullptr;
}

/// The enumerator named `name` (exact, case-sensitive match), or nullopt.
template <class Enum, std::size_t N>
constexpr std::optional<Enum> valueIn(const std::array<NamedValue<Enum>, N>& table,
                                      std::string_view name) noexcept {
  for (const NamedValue<Enum>& e : table)
    if (name == e.name) return e.value;
  return std::nullopt;
}

/// Which integrator advances the plant between samples.
enum class Integrator : std::uint8_t {
  cvode,  ///< CVODE (variable order, variable step): the reference path (default)
  /// The Dormand-Prince 5(4) explicit Runge-Kutta method (SUNDIALS'
  /// table), stepped by fingersmc itself on a fixed-size state: adaptive
  /// steps controlled by the embedded 4th-order solution with rtol and
  /// atol (PlantOptions::erk_fixed_steps_per_sample = 0), or N fixed steps
  /// per sample (N > 0). It replaced ARKODE's ERKStep, which took more
  /// steps at the same rtol, at two to three times the cost, for no better
  /// accuracy (docs/performance.md, "The own adaptive step").
  erk,
  /// An exponential integrator: Cox and Matthews' fourth-order ETDRK4,
  /// stepped by fingersmc with PlantOptions::etd_steps_per_sample fixed
  /// steps per sample. It integrates the fast linear viscous mode exactly
  /// (the matrix exponential of -M^-1 B, frozen at each segment's start)
  /// and only the slow rest explicitly, so it needs far fewer steps than
  /// an explicit method for the same accuracy (docs/performance.md, "The
  /// exponential integrator"). No error control: the step count is the
  /// accuracy setting. A finger that moves so fast that the velocity
  /// terms ETD takes explicitly dominate (one that has lost its track) is
  /// handed to the adaptive Dormand-Prince loop, with rtol and atol, until
  /// the next Plant::reset().
  etd,
};

inline constexpr std::array<NamedValue<Integrator>, 3> kIntegratorNames{{
    {Integrator::cvode, "cvode"},
    {Integrator::erk, "erk"},
    {Integrator::etd, "etd"},
}};

/// CVODE's linear multistep method and nonlinear solver.
enum class CvodeMethod : std::uint8_t {
  adams_functional,  ///< Adams-Moulton with fixed-point iteration (default: the plant is not stiff)
  bdf_newton,        ///< BDF with Newton iteration, dense direct solver, difference-quotient Jacobian
};

inline constexpr std::array<NamedValue<CvodeMethod>, 2> kCvodeMethodNames{{
    {CvodeMethod::adams_functional, "adams_functional"},
    {CvodeMethod::bdf_newton, "bdf_newton"},
}};

/// Model of the PIP friction fault.
enum class FrictionModel : std::uint8_t {
  /// Coulomb friction with real stick-slip (spec 3): -mu sign(th2') while
  /// sliding; while stuck th2' is exactly 0 and the friction is the holding
  /// torque f as long as |f| <= mu. Events located by root finding (default).
  exact,
  /// Regularized: tau_d,2 = -mu tanh(th2' / tanh_rate_scale_rad_s). No
  /// events; stiff for small rate scales. For comparison with other codes.
  tanh,
};

inline constexpr std::array<NamedValue<FrictionModel>, 2> kFrictionModelNames{{
    {FrictionModel::exact, "exact"},
    {FrictionModel::tanh, "tanh"},
}};

/// The PIP friction fault (paper eq. (17), spec 3 and 7).
struct FaultOptions {
  /// Switch the fault on at all. Default true (the paper scenario).
  bool enabled = true;
  /// mu: Coulomb (and static) friction torque at the PIP [N m]. Default
  /// 5e-4 (spec 7: half the peak PIP torque of the fault-free run).
  double mu_Nm = 5e-4;
  /// t_fault: time the friction switches on [s]; it acts on [t_fault, inf).
  /// Default 0.5 (paper). A stop/restart point of the integrator.
  double time_s = 0.5;
  /// Friction model. Default exact stick-slip.
  FrictionModel model = FrictionModel::exact;
  /// Rate scale of the tanh model [rad/s]. Default 0.01 rad/s: the
  /// friction reaches 76% of mu at 0.01 rad/s (0.57 deg/s). Smaller is
  /// closer to Coulomb but stiffer (slope mu / scale acts as a viscous term).
  double tanh_rate_scale_rad_s = 0.01;
};

/// The largest PlantOptions::erk_fixed_steps_per_sample accepted.
inline constexpr int kMaxErkFixedStepsPerSample = 100000;

/// Options of the plant simulator.
struct PlantOptions {
  /// Physical parameters of the simulated finger (spec 2). Default Table 1.
  Params<double> params{};
  /// Integrator. Default CVODE (the reference path).
  Integrator integrator = Integrator::cvode;
  /// CVODE method. Default Adams with functional iteration: the plant is
  /// not stiff, so Adams takes fewer and cheaper steps than BDF/Newton
  /// (figures: docs/performance.md, "Integrator settings: why the defaults").
  CvodeMethod cvode_method = CvodeMethod::adams_functional;
  /// Relative tolerance. Default 1e-8: on the paper scenario both
  /// integrators then stay near 1e-9 rad of a run at rtol 1e-12 or closer
  /// (figures: docs/performance.md, "Integrator settings: why the defaults").
  double rtol = 1e-8;
  /// Absolute tolerance on every state component (rad, rad/s; J for the
  /// energy-accounting states). Default 1e-9: rates are of order 1 rad/s,
  /// so it rarely binds, and a tighter one buys steps, not accuracy
  /// (docs/performance.md, "Integrator settings: why the defaults").
  double atol = 1e-9;
  /// Limit of internal steps per sample interval before the integrator
  /// gives up (SimulationError, CV_TOO_MUCH_WORK / RK_TOO_MUCH_WORK; the
  /// adaptive ERK counts its rejected steps too).
  /// Default 5000, far above what a sample of the paper scenario needs, so
  /// that only a runaway integration hits it.
  long max_steps_per_sample = 5000;
  /// Adaptive ERK: start each segment (sample, or the rest of one after an
  /// event) with the step the controller proposed after the first step of
  /// the last one, capped to the sample interval, instead of a fresh
  /// estimate: the input jumps at the start of every segment, so the start
  /// of the last one is the best guess of the next one's.
  /// Default true: far fewer rejected steps and right-hand sides than a
  /// fresh start at every sample (docs/performance.md, "The own adaptive
  /// step" and "The adaptive step's first step").
  bool erk_step_hint = true;
  /// ERK only: take N fixed, equal Dormand-Prince steps per sample
  /// interval instead of adaptive ones (a segment cut short by a stick/slip
  /// event or the fault's onset gets ceil(N * length / dt) equal steps, so
  /// every step ends exactly on the sample). 0 (default): adaptive, with
  /// rtol and atol. Both modes step SUNDIALS' Dormand-Prince table on a
  /// fixed-size state and locate the stick/slip events on the discrete
  /// solution by a bracketed root solve. There is no error
  /// control with N > 0: choose N by comparing with an adaptive run. The
  /// fast viscous mode (about -3600 1/s) bounds the useful N from below:
  /// too few steps per sample leave the explicit method's stability region
  /// (accuracy and cost against N: docs/performance.md, "Integrator
  /// settings: why the defaults"). At most kMaxErkFixedStepsPerSample and
  /// at most max_steps_per_sample.
  int erk_fixed_steps_per_sample = 0;
  /// ETD only: the number of equal steps per sample interval (a segment
  /// cut short by an event or the fault's onset gets ceil(N * length / dt)
  /// of them, as with fixed-step ERK), until a segment starts with the
  /// joints so fast that the Coriolis terms, which ETD takes explicitly,
  /// change within a step: from there to the next reset() the plant is
  /// stepped by the adaptive ERK loop with rtol and atol (or stops: see
  /// etd_hand_over). Default 3
  /// (accuracy and cost against N: docs/performance.md, "The exponential
  /// integrator"). Between 1 and kMaxErkFixedStepsPerSample, and with
  /// ETD at most max_steps_per_sample.
  int etd_steps_per_sample = 3;
  /// ETD only: what the plant does at the first segment where the finger
  /// moves too fast for ETD (see etd_steps_per_sample). true (default):
  /// the adaptive ERK loop takes over until reset(). false: advance()
  /// stops there with a SimulationError whose flagName() is
  /// "ETD_FAST_FINGER", for a caller that integrates such a run another
  /// way from its start (finger_sweep redoes it by adaptive ERK: such a
  /// finger's motion amplifies the errors of the ETD steps before it).
  bool etd_hand_over = true;
  /// CVODE: the same hint. Default false: CVODE restarts at order 1, and a
  /// step sized for the end of the previous sample's higher order is too
  /// long for order 1, so the hint costs nonlinear failures and right-hand
  /// sides (docs/performance.md, "Integrator settings: why the defaults").
  bool cvode_step_hint = false;
  /// Integrate the work of the input, the viscous friction and the fault
  /// as three extra states (energy(); for energy-balance checks). Default
  /// false: it adds error-controlled states and so changes the steps.
  bool energy_accounting = false;
  /// The PIP friction fault.
  FaultOptions fault{};

  /// Reports each bad field by name ("rtol", "fault.mu_Nm", and the
  /// Params' own names prefixed with "params.").
  static ValidationReport validate(const PlantOptions& o);
};

/// Counters of the integrator, summed over every sample and restart.
struct SolverStats {
  long samples = 0;              ///< calls of advance()
  long steps = 0;                ///< internal integrator steps
  long rhs_evals = 0;            ///< right-hand-side evaluations (excluding Jacobian differencing)
  long error_test_failures = 0;  ///< rejected steps (local error test)
  long nonlinear_failures = 0;   ///< nonlinear solver convergence failures (CVODE)
  long jacobian_evals = 0;       ///< Jacobian evaluations (CVODE BDF/Newton)
  long root_events = 0;          ///< roots located (stop or breakaway events)
  long stick_events = 0;         ///< transitions into sticking (incl. at sample boundaries)
  long slip_events = 0;          ///< transitions from sticking to sliding (breakaway)
  long restarts = 0;             ///< integrator (re)initializations
  long max_steps_in_sample = 0;  ///< most internal steps taken in one sample interval
  /// ETD: segments integrated by the adaptive ERK loop after the finger
  /// moved fast (Integrator::etd); 0 with the other integrators.
  long adaptive_segments = 0;
};

/// Work done on the finger since reset(), when PlantOptions::energy_accounting
/// is on [J]. Energy balance: (T + V)(t) - (T + V)(t0) = input_work_J
/// + fault_work_J - viscous_loss_J.
struct EnergyAccount {
  double input_work_J = 0;    ///< integral of u . th'
  double viscous_loss_J = 0;  ///< integral of sum b_i th_i'^2 (>= 0)
  double fault_work_J = 0;    ///< integral of tau_d . th' (<= 0: friction dissipates)
};

/// Phase of the PIP joint under the fault.
enum class PipPhase : std::uint8_t {
  no_fault,  ///< before t_fault, or fault disabled
  sliding,   ///< fault on, th2' != 0 (or tanh model)
  stuck,     ///< fault on, th2' exactly 0, holding torque within mu
};

inline constexpr std::array<NamedValue<PipPhase>, 3> kPipPhaseNames{{
    {PipPhase::no_fault, "no_fault"},
    {PipPhase::sliding, "sliding"},
    {PipPhase::stuck, "stuck"},
}};

/// The simulated finger. Between samples the input u is held constant
/// (spec 5) and the integrator is restarted at every sample, so a jump of
/// u is never smoothed over. Not copyable (owns SUNDIALS memory), movable.
/// advance() does not allocate per sample (N_Vectors are reused).
class Plant {
 public:
  /// Throws std::invalid_argument naming the bad fields when the options
  /// do not validate. The plant starts at rest at theta = 0, t = 0.
  explicit Plant(const PlantOptions& options);
  ~Plant();
  Plant(Plant&&) noexcept;
  Plant& operator=(Plant&&) noexcept;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  const PlantOptions& options() const noexcept;

  /// Restarts at state x0 and time t0 [s]; clears stats and energy.
  /// Throws std::invalid_argument for a non-finite x0 or t0.
  void reset(const JointState<double>& x0, double t0_s = 0.0);

  /// Integrates from time() to t_next_s (> time()) with u [N m] held
  /// constant, stopping exactly at t_next (and at t_fault, and at every
  /// stick/slip event in between). Throws SimulationError if the
  /// integrator fails, std::invalid_argument for t_next <= time() or a
  /// non-finite u. On return time() == t_next_s exactly.
  void advance(double t_next_s, const JointVector<double>& u);

  /// State at time() [rad, rad/s]. While stuck, omega(1) is exactly 0.0.
  const JointState<double>& state() const noexcept;
  /// Current time [s].
  double time() const noexcept;
  /// tau_d,2 [N m] acting now with the last input: 0 before t_fault,
  /// -mu sign(th2') while sliding (-mu tanh(.) for the tanh model), the
  /// holding torque f while stuck.
  double faultTorque() const noexcept;
  /// tau_d,2 [N m] that would act right after now if the input became u
  /// (a stuck joint may break away under the new u). This is the value a
  /// trace row k pairs with u_k.
  double faultTorque(const JointVector<double>& u) const noexcept;
  /// Time of the last stick/slip event located inside a sample interval
  /// by root finding [s]; NaN if there was none since reset().
  double lastEventTime() const noexcept;
  /// True while the PIP is stuck.
  bool stuck() const noexcept;
  /// Phase of the PIP now.
  PipPhase phase() const noexcept;
  /// Counters since the last reset().
  const SolverStats& stats() const noexcept;
  /// Work terms since the last reset() (zero unless energy_accounting).
  EnergyAccount energy() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The name of each enumerator in its table (kIntegratorNames, ...);
/// "unknown" for a value that is no enumerator.
const char* toString(Integrator v) noexcept;
const char* toString(CvodeMethod v) noexcept;
const char* toString(FrictionModel v) noexcept;
const char* toString(PipPhase v) noexcept;

/// The enumerator of that name in its table, or nullopt for any other text
/// (exact, case-sensitive match: the inverse of toString()).
std::optional<Integrator> parseIntegrator(std::string_view name) noexcept;
std::optional<CvodeMethod> parseCvodeMethod(std::string_view name) noexcept;
std::optional<FrictionModel> parseFrictionModel(std::string_view name) noexcept;
std::optional<PipPhase> parsePipPhase(std::string_view name) noexcept;

}  // namespace fingersmc::sim
