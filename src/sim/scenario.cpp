// SPDX-License-Identifier: BSD-3-Clause
// The sampled loop of spec 5 and 7: controller at t_k = k dt (an integer
// tick, never accumulated time), plant held at u_k on [t_k, t_k+1).
#include "fingersmc/sim/scenario.hpp"

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>

#include "fingersmc/kinematics.hpp"

namespace fingersmc::sim {

const char* controllerName(const ControllerOptions& o) noexcept {
  return std::visit(
      [](const auto& own) {
        using C = typename ControllerForOptions<std::decay_t<decltype(own)>, ControllerTypes<double>>::type;
        return ControllerTraits<C>::kName;
      },
      o);
}

const char* toString(ControllerScalar s) noexcept {
  for (const NamedValue<ControllerScalar>& e : kControllerScalarNames)
    if (e.value == s) return e.name;
  return "unknown";
}

std::optional<ControllerOptions> controllerOptionsNamed(std::string_view name) {
  std::optional<ControllerOptions> found;
  forEachType(ControllerTypes<double>{}, [&](auto tag) {
    using C = typename decltype(tag)::type;
    if (!found && name == ControllerTraits<C>::kName) found.emplace(std::in_place_type<typename C::Options>);
  });
  return found;
}

std::vector<std::string> controllerNames() {
  std::vector<std::string> names;
  forEachType(ControllerTypes<double>{},
              [&](auto tag) { names.emplace_back(ControllerTraits<typename decltype(tag)::type>::kName); });
  return names;
}

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

/// The controller model of a run: the plant's parameters (spec 7) or the
/// controller's own, masses and inertias times K (the mismatch option).
Params<double> controllerModel(const ScenarioOptions& o, const Params<double>& own) {
  Params<double> p = o.controller_model_from_plant ? o.plant.params : own;
  p.mass_kg *= o.model_scale;
  p.inertia_kgm2 *= o.model_scale;
  return p;
}

/// The selected controller's options with the scenario's dt, controller
/// model and allocation put in.
template <class Options>
Options effectiveOptions(const ScenarioOptions& o, const Options& own) {
  Options c = own;
  c.dt_s = o.dt_s;
  c.allocation = o.allocation;
  c.model = controllerModel(o, own.model);
  return c;
}

void validateReference(ValidationReport& r, const PolynomialReference<double>& ref) {
  if (ref.order < 0 || ref.order > PolynomialReference<double>::kMaxOrder)
    r.add("reference.order", -1, "must be in [0, 10]", static_cast<double>(ref.order));
  if (!std::isfinite(ref.t_begin_s)) r.add("reference.t_begin_s", -1, "must be finite", ref.t_begin_s);
  if (!std::isfinite(ref.t_end_s) || !(ref.t_end_s >= ref.t_begin_s))
    r.add("reference.t_end_s", -1, "must be finite and not before t_begin_s", ref.t_end_s);
  if (!std::isfinite(ref.t_mid_s)) r.add("reference.t_mid_s", -1, "must be finite", ref.t_mid_s);
  if (!std::isfinite(ref.half_span_s) || !(ref.half_span_s > 0.0))
    r.add("reference.half_span_s", -1, "must be positive and finite", ref.half_span_s);
  for (int i = 0; i < kJoints; ++i) {
    for (double c : ref.coeffs[static_cast<std::size_t>(i)]) {
      if (!std::isfinite(c)) {
        r.add("reference.coeffs", i, "must be finite", c);
        break;
      }
    }
  }
}

template <class List>
struct VariantOf;
template <class... C>
struct VariantOf<TypeList<C...>> {
  using type = std::variant<C...>;
};

template <class A, class B>
struct Concat;
template <class... A, class... B>
struct Concat<TypeList<A...>, TypeList<B...>> {
  using type = TypeList<A..., B...>;
};

/// The controllers a run can hold, in double and in float; std::visit
/// dispatches without virtual calls (no virtual function on the control
/// path).
using AnyController = VariantOf<Concat<ControllerTypes<double>, ControllerTypes<float>>::type>::type;

/// The controller whose options `Options` are.
template <class Options>
using ControllerOf = typename ControllerForOptions<Options, ControllerTypes<double>>::type;

AnyController makeController(const ScenarioOptions& o) {
  return std::visit(
      [&](const auto& own) {
        using C = ControllerOf<std::decay_t<decltype(own)>>;
        using F = typename RebindScalar<C, float>::type;
        switch (o.controller_scalar) {
          case ControllerScalar::float64:
            break;
          case ControllerScalar::float32:
            return AnyController(std::in_place_type<F>,
                                 castControllerOptions<float, C>(effectiveOptions(o, own)));
        }
        return AnyController(std::in_place_type<C>, effectiveOptions(o, own));
      },
      o.controller);
}

/// One controller step on the measured state (in the controller's own
/// scalar type: a float controller sees the state rounded to float, as
/// firmware does), its outputs put into the row and the counters.
template <class C>
JointVector<double> stepController(C& c, long k, const JointState<double>& seen,
                                   const ReferenceSample<double>& ref,
                                   const JointVector<double>& comparison_lambda, TraceRow& row,
                                   ScenarioResult& result) {
  using S = typename std::decay_t<decltype(c.u())>::Scalar;
  const JointState<S> x = seen.template cast<S>();
  const ReferenceSample<S> r = ref.template cast<S>();
  if (k == 0) c.reset(x.theta);
  TendonForces<S> forces;
  const JointVector<double> u = c.step(x, r, forces).template cast<double>();
  row.forces.flexor = forces.flexor.template cast<double>();
  row.forces.extensor = forces.extensor.template cast<double>();
  if constexpr (ControllerTraits<C>::kHasSlidingVariable) {
    row.sigma = c.sigma().template cast<double>();
  } else {
    // No sliding variable: spec 5's sigma with the paper's slopes, for comparison.
    row.sigma = comparison_lambda.cwiseProduct(ref.theta - seen.theta) + (ref.omega - seen.omega);
  }
  row.u_eq_hat = c.uEqHat().template cast<double>();
  if (c.status() == Status::clipped || c.allocationStatus() == Status::clipped) ++result.clipped_samples;
  result.controller_faults = c.faultCount();
  return u;
}

/// Validates the selected controller's effective options under `prefix`;
/// the allocation, dt and (when copied from the plant) model are reported
/// under their own names already.
template <class Controller>
void validateController(ValidationReport& r, const ScenarioOptions& o,
                        const typename Controller::Options& own, bool dt_ok) {
  typename Controller::Options c = own;
  c.dt_s = dt_ok ? o.dt_s : 1e-3;
  c.allocation = AllocationOptions<double>{};
  const bool model_reported = o.controller_model_from_plant && !fingersmc::validate(o.plant.params).ok();
  const bool scale_ok = std::isfinite(o.model_scale) && o.model_scale > 0.0;
  c.model = model_reported || !scale_ok ? Params<double>{} : controllerModel(o, own.model);
  const std::string prefix = std::string(ControllerTraits<Controller>::kField) + ".";
  const ValidationReport own_report = Controller::validate(c);
  appendPrefixed(r, own_report, prefix.c_str());
  // In float a valid double option can still fail (a dt that underflows).
  if (own_report.ok() && o.controller_scalar == ControllerScalar::float32) {
    using F = typename RebindScalar<Controller, float>::type;
    appendPrefixed(r, F::validate(castControllerOptions<float, Controller>(c)), prefix.c_str());
  }
}

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// A sample time for a message: 9 significant digits, so that k * dt reads
/// "0.47", not its last-bit rounding "0.47000000000000003".
std::string timeText(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", t_s);
  return buf;
}

/// Throws DivergenceError when the row just delivered leaves the bounds.
void checkDivergence(const DivergenceOptions& d, long k, const TraceRow& row, long consecutive_faults) {
  static const char* const kJointNames[kJoints] = {"MCP", "PIP", "DIP"};
  const JointState<double> state{row.theta, row.omega};
  for (int i = 0; i < kJoints; ++i) {
    const double th = row.theta(i);
    if (std::abs(th) > d.max_abs_angle_rad || std::isnan(th)) {
      throw DivergenceError(DivergenceKind::angle, k, row.t_s, i, th, state,
                            "diverged at sample " + std::to_string(k) + " (t = " + timeText(row.t_s) +
                                " s): " + kJointNames[i] + " angle " + shortest(th) + " rad (" +
                                shortest(th * kRadToDeg) + " deg) is beyond the limit of " +
                                shortest(d.max_abs_angle_rad) + " rad");
    }
  }
  if (d.max_consecutive_faults > 0 && consecutive_faults >= d.max_consecutive_faults) {
    throw DivergenceError(DivergenceKind::faulting, k, row.t_s, -1, static_cast<double>(consecutive_faults),
                          state,
                          "diverged at sample " + std::to_string(k) + " (t = " + timeText(row.t_s) +
                              " s): the controller rejected " + std::to_string(consecutive_faults) +
                              " measurements in a row (the limit)");
  }
}

}  // namespace

ValidationReport DivergenceOptions::validate(const DivergenceOptions& o) {
  ValidationReport r;
  if (std::isnan(o.max_abs_angle_rad) || !(o.max_abs_angle_rad > 0.0))
    r.add("max_abs_angle_rad", -1, "must be positive (infinity for no limit)", o.max_abs_angle_rad);
  if (o.max_consecutive_faults < 0)
    r.add("max_consecutive_faults", -1, "must not be negative (0 for no limit)",
          static_cast<double>(o.max_consecutive_faults));
  return r;
}

ValidationReport ScenarioOptions::validate(const ScenarioOptions& o) {
  ValidationReport r;
  const bool dur_ok = std::isfinite(o.duration_s) && o.duration_s > 0.0;
  const bool dt_ok = std::isfinite(o.dt_s) && o.dt_s > 0.0;
  if (!dur_ok) r.add("duration_s", -1, "must be positive and finite", o.duration_s);
  if (!dt_ok) r.add("dt_s", -1, "must be positive and finite", o.dt_s);
  if (o.max_samples < 1) r.add("max_samples", -1, "must be at least 1", static_cast<double>(o.max_samples));
  if (dur_ok && dt_ok && o.max_samples >= 1) {
    const double ratio = o.duration_s / o.dt_s;
    if (!(ratio <= static_cast<double>(o.max_samples)))
      r.add("duration_s", -1, "needs more samples (duration_s / dt_s) than max_samples", ratio);
  }
  if (!std::isfinite(o.model_scale) || !(o.model_scale > 0.0))
    r.add("model_scale", -1, "must be positive and finite", o.model_scale);
  validateReference(r, o.reference);
  if (!o.start_on_reference) {
    if (!o.initial_state.theta.allFinite()) r.add("initial_state.theta", -1, "must be finite", 0.0);
    if (!o.initial_state.omega.allFinite()) r.add("initial_state.omega", -1, "must be finite", 0.0);
  }
  const ValidationReport plant = PlantOptions::validate(o.plant);
  appendPrefixed(r, plant, "plant.");
  appendPrefixed(r, fingersmc::validate(o.allocation), "allocation.");
  appendPrefixed(r, MeasurementOptions::validate(o.measurement), "measurement.");
  appendPrefixed(r, DivergenceOptions::validate(o.divergence), "divergence.");
  if (o.controller_scalar != ControllerScalar::float64 && o.controller_scalar != ControllerScalar::float32)
    r.add("controller_scalar", -1, "is not a known scalar type", static_cast<double>(o.controller_scalar));
  std::visit(
      [&](const auto& own) {
        validateController<ControllerOf<std::decay_t<decltype(own)>>>(r, o, own, dt_ok);
      },
      o.controller);
  return r;
}

ScenarioOptions defaultScenario(const PolynomialReference<double>& reference) {
  ScenarioOptions o;
  o.reference = reference;
  return o;
}

long sampleCount(const ScenarioOptions& o) noexcept {
  // The 1e-9 guard keeps 0.96 / 0.001 = 959.9999... from giving 961 rows
  // of 960 intervals plus one.
  const double ratio = o.duration_s / o.dt_s;
  if (!(ratio > 0.0) || !std::isfinite(ratio)) return 0;
  const long n = static_cast<long>(std::ceil(ratio - 1e-9));
  return n < 1 ? 1 : n;
}

namespace {

/// The sampled loop; `step(k, measured, reference, row, result)` computes
/// u_k (and fills the row's controller columns), then returns whether the
/// controller rejected the measurement.
void requireValid(const ScenarioOptions& o) {
  const ValidationReport r = ScenarioOptions::validate(o);
  if (!r.ok()) throw std::invalid_argument("invalid scenario: " + describe(r));
}

template <class Step>
ScenarioResult runLoop(const ScenarioOptions& o, const RowSink& sink, Step&& step) {
  const long n_samples = sampleCount(o);

  Plant plant(o.plant);
  const Model<double> plant_model(o.plant.params);  // tip position and R(th) of the real finger
  Sensor sensor(o.measurement);

  JointState<double> x0 = o.initial_state;
  if (o.start_on_reference) {
    x0.theta = o.reference.evaluate(0.0).theta;  // spec 7: th(0) = th_r(0), at rest
    x0.omega.setZero();
  }
  plant.reset(x0, 0.0);

  long consecutive_faults = 0;
  ScenarioResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  TraceRow row;
  for (long k = 0; k <= n_samples; ++k) {
    const double t_k = static_cast<double>(k) * o.dt_s;  // spec 7: integer tick
    const JointState<double>& x = plant.state();
    const JointState<double> seen = sensor.measure(x);
    const ReferenceSample<double> ref = o.reference.evaluate(t_k);
    JointVector<double> u;
    const bool controller_faulted = step(k, seen, ref, row, result, u);
    const Trig<double> trig(x.theta);
    const JointVector<double> input =
        o.drive_through_tendons ? tendonMap(plant_model, trig).jointTorques(row.forces) : u;
    row.t_s = t_k;
    row.theta_ref = ref.theta;
    row.theta = x.theta;
    row.omega = x.omega;
    row.u = u;
    row.tip_m = fingertipPosition(plant_model, trig);
    row.tau_fault_2_Nm = plant.faultTorque(input);
    sink(row);
    ++result.row_count;
    consecutive_faults = controller_faulted ? consecutive_faults + 1 : 0;
    try {
      checkDivergence(o.divergence, k, row, consecutive_faults);
    } catch (DivergenceError& e) {
      e.setCounters({plant.stats(), result.controller_faults, result.clipped_samples});
      throw;
    }
    if (k < n_samples) plant.advance(static_cast<double>(k + 1) * o.dt_s, input);
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  result.stats = plant.stats();
  result.simulated_time_s = static_cast<double>(n_samples) * o.dt_s;
  return result;
}

}  // namespace

ScenarioResult runScenario(const ScenarioOptions& o, const RowSink& sink) {
  requireValid(o);
  AnyController controller = makeController(o);
  const JointVector<double> comparison_lambda = SlidingModeController<double>::Options{}.lambda_per_s;
  return runLoop(o, sink,
                 [&](long k, const JointState<double>& seen, const ReferenceSample<double>& ref,
                     TraceRow& row, ScenarioResult& result, JointVector<double>& u) {
                   return std::visit(
                       [&](auto& c) {
                         u = stepController(c, k, seen, ref, comparison_lambda, row, result);
                         return c.fault();
                       },
                       controller);
                 });
}

ScenarioResult runScenario(const ScenarioOptions& o, const RowSink& sink,
                           const ExternalController& external) {
  requireValid(o);
  std::uint32_t faults = 0;
  return runLoop(o, sink,
                 [&](long k, const JointState<double>& seen, const ReferenceSample<double>& ref,
                     TraceRow& row, ScenarioResult& result, JointVector<double>& u) {
                   const ExternalStep out = external(k, seen, ref);
                   u = out.u;
                   row.sigma = out.sigma;
                   row.u_eq_hat = out.u_eq_hat;
                   row.forces = out.forces;
                   faults += out.fault ? 1u : 0u;
                   result.controller_faults = faults;
                   if (out.clipped) ++result.clipped_samples;
                   return out.fault;
                 });
}

ScenarioResult runScenario(const ScenarioOptions& o) {
  std::vector<TraceRow> rows;
  const long n = sampleCount(o);
  if (n > 0 && n < o.max_samples) rows.reserve(static_cast<std::size_t>(n) + 1);
  ScenarioResult result = runScenario(o, [&rows](const TraceRow& row) { rows.push_back(row); });
  result.rows = std::move(rows);
  return result;
}

void TrackingAccumulator::add(const TraceRow& row) noexcept {
  const JointVector<double> e = (row.theta_ref - row.theta) * kRadToDeg;
  s_.max_error_deg = s_.max_error_deg.cwiseMax(e.cwiseAbs());
  sum_sq_ += e.cwiseAbs2();
  ++s_.rows;
  if (row.t_s >= fault_time_s_) {
    s_.max_error_after_fault_deg = s_.max_error_after_fault_deg.cwiseMax(e.cwiseAbs());
    sum_sq_after_ += e.cwiseAbs2();
    ++s_.rows_after_fault;
  }
  s_.peak_flexor_N = s_.peak_flexor_N.cwiseMax(row.forces.flexor);
  s_.peak_extensor_N = s_.peak_extensor_N.cwiseMax(row.forces.extensor);
}

TrackingSummary TrackingAccumulator::summary() const noexcept {
  TrackingSummary s = s_;
  if (s.rows > 0) s.rms_error_deg = (sum_sq_ / static_cast<double>(s.rows)).cwiseSqrt();
  if (s.rows_after_fault > 0)
    s.rms_error_after_fault_deg = (sum_sq_after_ / static_cast<double>(s.rows_after_fault)).cwiseSqrt();
  return s;
}

TrackingSummary summarize(const ScenarioResult& result, double fault_time_s) {
  TrackingAccumulator acc(fault_time_s);
  for (const TraceRow& row : result.rows) acc.add(row);
  return acc.summary();
}

}  // namespace fingersmc::sim
