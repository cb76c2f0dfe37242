// SPDX-License-Identifier: BSD-3-Clause
// The sampled control loop (spec 5 and 7): a controller at the sample
// times t_k = k dt, the simulated finger held at u_k on [t_k, t_k+1), and
// the trace and tracking summary of the run. Host only.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "fingersmc/controllers.hpp"
#include "fingersmc/reference.hpp"
#include "fingersmc/sim/divergence.hpp"
#include "fingersmc/sim/measurement.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/tendons.hpp"

namespace fingersmc::sim {

/// The options of any controller of the library (ControllerTypes in
/// controllers.hpp): the one a scenario holds is the one it runs.
template <class List>
struct OptionsVariantOf;
template <class... C>
struct OptionsVariantOf<TypeList<C...>> {
  using type = std::variant<typename C::Options...>;
};
using ControllerOptions = typename OptionsVariantOf<ControllerTypes<double>>::type;

/// The command-line name of the controller whose options `o` holds
/// ("smc", "smc-model", "ctc", "pid": ControllerTraits::kName).
const char* controllerName(const ControllerOptions& o) noexcept;

/// The default options of the controller named `name`, or nothing when no
/// controller has that name.
std::optional<ControllerOptions> controllerOptionsNamed(std::string_view name);

/// The names of every controller, in ControllerTypes order.
std::vector<std::string> controllerNames();

/// The scalar type the controller computes in; the plant is always double.
enum class ControllerScalar : std::uint8_t {
  float64,  ///< double (default)
  float32,  ///< float, as on a microcontroller's FPU: the measured state and the
            ///< reference are rounded to float at every sample, the outputs widened back
};

/// The names of ControllerScalar, the command line's spelling (a table in
/// the header, like plant.hpp's, so that option tables need no simulator).
inline constexpr std::array<NamedValue<ControllerScalar>, 2> kControllerScalarNames{{
    {ControllerScalar::float64, "double"},
    {ControllerScalar::float32, "float"},
}};

/// "double" / "float" (kControllerScalarNames).
const char* toString(ControllerScalar s) noexcept;

/// One closed-loop run.
struct ScenarioOptions {
  /// Reference trajectory (spec 6). Default: a zero polynomial (hold 0);
  /// use defaultScenario() for the paper's fit.
  PolynomialReference<double> reference{};
  /// Run length [s]. The run has N = ceil(duration_s / dt_s - 1e-9)
  /// sample intervals and N + 1 trace rows, the last at t_N = N dt
  /// (>= duration_s, < duration_s + dt_s). Default 0.96 (spec 7).
  double duration_s = 0.96;
  /// Sampling time [s]; it overrides the controllers' own dt_s. Default 1e-3.
  double dt_s = 1e-3;
  /// The controller in the loop and its options: the options of one of
  /// ControllerTypes (e.g. `PidController<double>::Options{}` selects the
  /// PID). Default: the paper's SMC with its defaults. The runner replaces
  /// their dt_s by the scenario's dt_s, the model by the controller model
  /// (see controller_model_from_plant) and the allocation by the
  /// scenario's allocation.
  ControllerOptions controller{};
  /// The controller's scalar type (its options are converted to it).
  /// Default double.
  ControllerScalar controller_scalar = ControllerScalar::float64;
  /// The controller's model is a copy of plant.params (spec 7: "controller
  /// model equal to the plant's") when true (default); when false, the
  /// controller's own Options::model is used. Either way it is
  /// then scaled by model_scale.
  bool controller_model_from_plant = true;
  /// K: the controller model's masses and inertias are multiplied by K
  /// (a model mismatch; the plant keeps its own). Default 1.
  double model_scale = 1.0;
  /// Start at th(0) = th_r(0), th'(0) = 0 (spec 7) when true (default),
  /// else at initial_state.
  bool start_on_reference = true;
  /// Initial state when start_on_reference is false.
  JointState<double> initial_state{};
  /// The simulated finger (parameters, integrator, fault).
  PlantOptions plant{};
  /// Pull-only tendon allocation of the controller's torque (spec 4).
  AllocationOptions<double> allocation{};
  /// When true the plant is driven by R(th_k) F_k of the allocated forces
  /// (R of the plant at the true th_k, held over the sample), so tendon
  /// force limits act on the plant; when false (default) by u_k itself.
  bool drive_through_tendons = false;
  /// Sensor model between plant and controller. Default: perfect.
  MeasurementOptions measurement{};
  /// When the run counts as diverged and stops (DivergenceError).
  DivergenceOptions divergence{};
  /// Largest sample count accepted (a guard against a mistyped dt).
  /// Default 100 million.
  long max_samples = 100000000;

  /// Reports each bad field by name: "duration_s", "dt_s", "model_scale",
  /// "reference.order", ..., and the nested options prefixed ("plant.rtol",
  /// "plant.params.mass_kg", "smc.gamma_per_s", "allocation.pretension_N",
  /// "measurement.angle_noise_std_rad"; the controller's under its
  /// ControllerTraits::kField: "smc.", "smc_model.", "ctc.", "pid.").
  static ValidationReport validate(const ScenarioOptions& o);
};

/// The paper scenario of spec 7 with the given reference fit (every other
/// field at its default).
ScenarioOptions defaultScenario(const PolynomialReference<double>& reference);

/// N, the number of sample intervals of a run (see duration_s).
long sampleCount(const ScenarioOptions& o) noexcept;

/// One row of the trace: row k holds the true plant state at t_k = k dt
/// and the control u_k applied on [t_k, t_k+1); the last row (k = N) holds
/// the state at t_N and the control that would be applied next.
struct TraceRow {
  double t_s = 0;                                               ///< t_k [s]
  JointVector<double> theta_ref = JointVector<double>::Zero();  ///< th_r(t_k) [rad]
  JointVector<double> theta = JointVector<double>::Zero();      ///< th(t_k), true [rad]
  JointVector<double> omega = JointVector<double>::Zero();      ///< th'(t_k), true [rad/s]
  /// Sliding variable sigma_k = Lambda e + e' [rad/s] of the measured
  /// state: the controller's own where it has one (smc, smc_model); for
  /// the others, computed with the paper SMC's default slopes Lambda for
  /// comparison.
  JointVector<double> sigma = JointVector<double>::Zero();
  JointVector<double> u = JointVector<double>::Zero();  ///< controller torque u_k [N m]
  /// The model-free or model-based part of u_k [N m]: smc: the filtered
  /// u_eq_hat (spec 5); smc_model: the model's u_eq; ctc: the feed-forward
  /// M th_r'' + C + G; pid: the gravity feed-forward (0 without).
  JointVector<double> u_eq_hat = JointVector<double>::Zero();
  TendonForces<double> forces{};                    ///< allocated tendon forces [N]
  Vector2<double> tip_m = Vector2<double>::Zero();  ///< fingertip, true [m]
  double tau_fault_2_Nm = 0;                        ///< PIP fault torque acting at t_k with u_k [N m]
};

/// The outcome of a run.
struct ScenarioResult {
  std::vector<TraceRow> rows;           ///< N + 1 rows (empty when streamed to a sink)
  long row_count = 0;                   ///< rows produced (stored or streamed)
  SolverStats stats{};                  ///< integrator counters
  std::uint32_t controller_faults = 0;  ///< controller steps that faulted (bad input)
  std::uint32_t clipped_samples = 0;    ///< samples where a torque or force limit was active
  double wall_time_s = 0;               ///< wall time of the loop, the sink (row storage or writing) included
  double simulated_time_s = 0;          ///< t_N [s]
};

/// Called once per trace row, in order.
using RowSink = std::function<void(const TraceRow&)>;

/// Runs the loop and stores every row. Throws std::invalid_argument (the
/// message names each bad field, see ScenarioOptions::validate),
/// SimulationError (integrator failure: flag, time, state) or its subclass
/// DivergenceError (the run left the bounds of options.divergence).
ScenarioResult runScenario(const ScenarioOptions& options);

/// Runs the loop and hands each row to `sink` instead of storing it
/// (result.rows stays empty): for long runs and for writing as it goes.
/// The sink may throw; the exception propagates. On a DivergenceError the
/// sink has received every row up to the sample that diverged.
ScenarioResult runScenario(const ScenarioOptions& options, const RowSink& sink);

/// What a controller outside this process (firmware on a target, reached
/// over a link) computed for one sample.
struct ExternalStep {
  JointVector<double> u = JointVector<double>::Zero();         ///< u_k [N m]
  JointVector<double> sigma = JointVector<double>::Zero();     ///< its sigma_k (the trace's column)
  JointVector<double> u_eq_hat = JointVector<double>::Zero();  ///< its u_eq_hat_k [N m]
  TendonForces<double> forces{};                               ///< its allocated tendon forces [N]
  bool fault = false;                                          ///< it rejected the measurement
  bool clipped = false;                                        ///< a torque or force limit was active
};

/// Called once per sample k, in order, with the measured state and the
/// reference at t_k; returns what the external controller computed. It
/// may throw (a link failure ends the run; the exception propagates).
using ExternalController = std::function<ExternalStep(long k, const JointState<double>& measured,
                                                      const ReferenceSample<double>& ref)>;

/// runScenario() with the controller outside: `external` replaces the
/// controller that options.controller names (whose options then only
/// describe it: validated, not run). Everything else, the plant, sensor,
/// tendons, divergence bounds and rows, is as in runScenario().
ScenarioResult runScenario(const ScenarioOptions& options, const RowSink& sink,
                           const ExternalController& external);

/// Tracking errors e = th_r - th in degrees and peak tendon forces.
struct TrackingSummary {
  JointVector<double> max_error_deg = JointVector<double>::Zero();              ///< max |e| over all rows
  JointVector<double> rms_error_deg = JointVector<double>::Zero();              ///< RMS of e over all rows
  JointVector<double> max_error_after_fault_deg = JointVector<double>::Zero();  ///< rows with t >= t_fault
  JointVector<double> rms_error_after_fault_deg = JointVector<double>::Zero();  ///< rows with t >= t_fault
  TendonVector<double> peak_flexor_N = TendonVector<double>::Zero();
  TendonVector<double> peak_extensor_N = TendonVector<double>::Zero();
  long rows = 0;              ///< rows summarized
  long rows_after_fault = 0;  ///< rows with t >= t_fault (0: after-fault fields are 0)
};

/// Builds a TrackingSummary row by row (for streamed runs).
class TrackingAccumulator {
 public:
  /// Rows with t_s >= fault_time_s count as "after the fault"; pass
  /// +infinity when there is none.
  explicit TrackingAccumulator(double fault_time_s) noexcept : fault_time_s_(fault_time_s) {}
  void add(const TraceRow& row) noexcept;
  TrackingSummary summary() const noexcept;

 private:
  double fault_time_s_;
  TrackingSummary s_{};
  JointVector<double> sum_sq_ = JointVector<double>::Zero();
  JointVector<double> sum_sq_after_ = JointVector<double>::Zero();
};

/// Summary of a stored run (rows with t >= fault_time_s are "after the fault").
TrackingSummary summarize(const ScenarioResult& result, double fault_time_s);

}  // namespace fingersmc::sim
