// SPDX-License-Identifier: BSD-3-Clause
// Tests of the scenario runner (sim/scenario.hpp): spec 7's figures, the
// sample/row conventions, validation, streaming, model mismatch, tendon
// drive, and the sensor model's portable noise.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingersmc/sim/measurement.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "support/paper_reference.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using namespace fingersmc::sim;
using Vec = JointVector<double>;

using fingersmc::test::paperReference;

bool mentions(const std::string& text, const char* what) { return text.find(what) != std::string::npos; }

}  // namespace

TEST_CASE("the default scenario reproduces the maximum tracking errors of spec 7") {
  const ScenarioOptions o = defaultScenario(paperReference());
  const ScenarioResult r = runScenario(o);
  const TrackingSummary s = summarize(r, o.plant.fault.time_s);
  // Spec 7: an independent implementation gives 0.062 / 0.188 / 0.238 deg
  // (0.0624 / 0.1884 / 0.2375 to four digits, RK4 at 5 us with tanh
  // friction). Tolerance 1e-3 deg: the spec's rounding plus the difference
  // between its tanh friction and our exact stick-slip.
  CHECK(s.max_error_deg(0) == Approx(0.0624).margin(1e-3));
  CHECK(s.max_error_deg(1) == Approx(0.1884).margin(1e-3));
  CHECK(s.max_error_deg(2) == Approx(0.2375).margin(1e-3));
  // Within the paper's reported bounds (MCP < 0.1 deg, PIP and DIP < 0.8 deg).
  CHECK(s.max_error_deg(0) < 0.1);
  CHECK(s.max_error_deg(1) < 0.8);
  CHECK(s.max_error_deg(2) < 0.8);
  CHECK(r.controller_faults == 0);
  // Fault-free run: the fault is what sets the maxima above (PIP, DIP).
  ScenarioOptions nf = o;
  nf.plant.fault.enabled = false;
  const TrackingSummary s0 = summarize(runScenario(nf), o.plant.fault.time_s);
  CHECK(s0.max_error_after_fault_deg(1) < 0.5 * s.max_error_after_fault_deg(1));
}

TEST_CASE("a friction of 2e-3 N m gives the PIP error of about 0.77 deg of spec 7") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.mu_Nm = 2e-3;
  const TrackingSummary s = summarize(runScenario(o), o.plant.fault.time_s);
  // Spec 7 gives "about 0.77 deg": 0.01 deg is the last digit it states.
  CHECK(s.max_error_deg(1) == Approx(0.77).margin(0.01));
}

TEST_CASE("rows are at integer ticks: N + 1 rows, t_k = k dt, the last at the duration") {
  ScenarioOptions o = defaultScenario(paperReference());
  REQUIRE(sampleCount(o) == 960);  // 0.96 / 0.001 in floating point is 959.99999...
  const ScenarioResult r = runScenario(o);
  REQUIRE(r.rows.size() == 961);
  CHECK(r.row_count == 961);
  for (std::size_t k = 0; k < r.rows.size(); ++k) REQUIRE(r.rows[k].t_s == static_cast<double>(k) * 1e-3);
  CHECK(r.rows.back().t_s == Approx(0.96).epsilon(1e-15));
  CHECK(r.simulated_time_s == r.rows.back().t_s);
  CHECK(r.stats.samples == 960);
  // Row 0: the finger at rest on the reference (spec 7), gravity-started filter.
  CHECK(r.rows[0].theta == r.rows[0].theta_ref);
  CHECK(r.rows[0].omega == Vec::Zero());
  // A duration that is not a multiple of dt rounds up to whole samples.
  o.duration_s = 0.0105;
  CHECK(sampleCount(o) == 11);
  o.duration_s = 0.01;
  CHECK(sampleCount(o) == 10);
}

TEST_CASE("the trace columns hold what they name") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.6;
  const ScenarioResult r = runScenario(o);
  const fingersmc::Model<double> m(o.plant.params);
  for (const TraceRow& row : r.rows) {
    const fingersmc::Trig<double> tr(row.theta);
    // The tip from kinematics.hpp at the true angles; forces reproduce u (no limits).
    REQUIRE((row.tip_m - fingersmc::fingertipPosition(m, tr)).norm() < 1e-15);
    REQUIRE((fingersmc::tendonMap(m, tr).jointTorques(row.forces) - row.u).norm() <
            1e-12 * (1 + row.u.norm()));
    REQUIRE((row.forces.flexor.array() >= 0).all());
    REQUIRE((row.forces.extensor.array() >= 0).all());
    if (row.t_s < o.plant.fault.time_s) REQUIRE(row.tau_fault_2_Nm == 0.0);
    REQUIRE(std::abs(row.tau_fault_2_Nm) <= o.plant.fault.mu_Nm);
    // sigma = Lambda e + e' (spec 5) from the (perfect) measurement.
    const Vec sigma = 50.0 * (row.theta_ref - row.theta) + (o.reference.evaluate(row.t_s).omega - row.omega);
    REQUIRE((row.sigma - sigma).norm() < 1e-9 * (1 + sigma.norm()));
  }
  // The fault torque is nonzero after t_fault (the PIP slides or sticks).
  CHECK(r.rows[550].tau_fault_2_Nm != 0.0);
}

TEST_CASE("streaming rows to a sink gives the stored rows") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.55;
  const ScenarioResult stored = runScenario(o);
  std::size_t k = 0;
  bool same = true;
  TrackingAccumulator acc(o.plant.fault.time_s);
  const ScenarioResult streamed = runScenario(o, [&](const TraceRow& row) {
    same = same && k < stored.rows.size() && row.theta == stored.rows[k].theta && row.u == stored.rows[k].u &&
           row.t_s == stored.rows[k].t_s;
    acc.add(row);
    ++k;
  });
  CHECK(same);
  CHECK(k == stored.rows.size());
  CHECK(streamed.rows.empty());
  CHECK(streamed.row_count == stored.row_count);
  const TrackingSummary a = acc.summary(), b = summarize(stored, o.plant.fault.time_s);
  CHECK(a.max_error_deg == b.max_error_deg);
  CHECK(a.rms_error_deg == b.rms_error_deg);
  CHECK(a.rows_after_fault == 51);  // t = 0.500 .. 0.550
}

TEST_CASE("the summary's maxima and RMS follow their definitions") {
  ScenarioResult r;
  TraceRow a, b;
  a.t_s = 0.0;
  a.theta_ref = Vec(0.01, 0, 0);
  b.t_s = 1.0;
  b.theta_ref = Vec(0, -0.02, 0);
  b.forces.flexor = Vec(1, 2, 3);
  r.rows = {a, b};
  const TrackingSummary s = summarize(r, 0.5);
  const double deg = 180.0 / 3.14159265358979323846;
  CHECK(s.max_error_deg(0) == Approx(0.01 * deg));
  CHECK(s.rms_error_deg(0) == Approx(0.01 * deg / std::sqrt(2.0)));
  CHECK(s.max_error_after_fault_deg(0) == 0.0);
  CHECK(s.max_error_after_fault_deg(1) == Approx(0.02 * deg));
  CHECK(s.rows_after_fault == 1);
  CHECK(s.peak_flexor_N == Vec(1, 2, 3));
}

TEST_CASE("scenario options are validated field by field, with nested names") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.dt_s = 0.0;
  o.model_scale = -1.0;
  o.plant.rtol = -1.0;
  o.plant.params.mass_kg(0) = 0.0;
  std::get<fingersmc::SlidingModeController<double>::Options>(o.controller).gamma_per_s(2) = 0.0;
  o.allocation.pretension_N = -1.0;
  o.measurement.angle_noise_std_rad = -1.0;
  o.reference.half_span_s = 0.0;
  const std::string text = describe(ScenarioOptions::validate(o));
  for (const char* field :
       {"dt_s", "model_scale", "plant.rtol", "plant.params.mass_kg[0]", "smc.gamma_per_s[2]",
        "allocation.pretension_N", "measurement.angle_noise_std_rad", "reference.half_span_s"})
    CHECK(mentions(text, field));
  // The plant's bad mass is reported once, not again as the controller model's.
  CHECK(!mentions(text, "smc.mass_kg"));
  try {
    (void)runScenario(o);
    FAIL("expected std::invalid_argument");
  } catch (const std::invalid_argument& e) {
    CHECK(mentions(e.what(), "plant.rtol"));
  }
  ScenarioOptions huge = defaultScenario(paperReference());
  huge.dt_s = 1e-12;  // 1e12 samples: a mistyped dt
  CHECK(mentions(describe(ScenarioOptions::validate(huge)), "duration_s"));
  CHECK(ScenarioOptions::validate(defaultScenario(paperReference())).ok());
}

TEST_CASE("model_scale changes the controller's model only") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.3;
  const ScenarioResult base = runScenario(o);
  o.model_scale = 1.2;
  const ScenarioResult heavy = runScenario(o);
  // Row 0: same plant start; the gravity-started filter scales with K (spec 7).
  CHECK(heavy.rows[0].theta == base.rows[0].theta);
  CHECK(heavy.rows[0].u_eq_hat.isApprox(1.2 * base.rows[0].u_eq_hat, 1e-12));
  const TrackingSummary sb = summarize(base, 1.0), sh = summarize(heavy, 1.0);
  CHECK((sh.max_error_deg - sb.max_error_deg).cwiseAbs().maxCoeff() > 1e-4);
}

TEST_CASE("driving through the tendons equals driving by u without limits, and a force limit acts") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.3;
  const ScenarioResult direct = runScenario(o);
  o.drive_through_tendons = true;
  const ScenarioResult tendons = runScenario(o);
  double d = 0;
  for (std::size_t k = 0; k < direct.rows.size(); ++k)
    d = std::max(d, (direct.rows[k].theta - tendons.rows[k].theta).cwiseAbs().maxCoeff());
  // R(th) F reproduces u to rounding (1e-12 relative); through the loop
  // that stays far below 1e-9 rad.
  CHECK(d < 1e-9);
  CHECK(tendons.clipped_samples == 0);
  // Limit the PIP flexor to half its peak: the plant sees the clipped force.
  const TrackingSummary s = summarize(direct, 1.0);
  o.allocation.max_flexor_N(1) = 0.5 * s.peak_flexor_N(1);
  // So starved, the PIP loses control and spins beyond a revolution: by
  // default the run stops as diverged ...
  CHECK_THROWS_AS(runScenario(o), DivergenceError);
  // ... and with the bounds lifted it shows what the clipped force did.
  o.divergence.max_abs_angle_rad = std::numeric_limits<double>::infinity();
  o.divergence.max_consecutive_faults = 0;
  const ScenarioResult limited = runScenario(o);
  CHECK(limited.clipped_samples > 0);
  CHECK(summarize(limited, 1.0).max_error_deg(1) > 2 * s.max_error_deg(1));
}

TEST_CASE("the noise generator is xoshiro256** seeded by SplitMix64, normals by Box-Muller") {
  // Reference values from an independent Python implementation of the
  // published algorithms (seed 1); bits exact, normals to 1e-15 (libm
  // differences of an ulp).
  NormalGenerator g(1);
  CHECK(g.nextBits() == 0xb3f2af6d0fc710c5ULL);
  CHECK(g.nextBits() == 0x853b559647364ceaULL);
  CHECK(g.nextBits() == 0x92f89756082a4514ULL);
  NormalGenerator n(1);
  CHECK(n.nextNormal() == Approx(-0.8327414344656706).epsilon(1e-15));
  CHECK(n.nextNormal() == Approx(-0.10752148995724783).epsilon(1e-15));
  CHECK(n.nextNormal() == Approx(-0.8173209811151118).epsilon(1e-15));
  CHECK(n.nextNormal() == Approx(0.66473296917503).epsilon(1e-15));
  // Moments over 2e5 draws: mean within 4 sigma/sqrt(N) = 0.009, variance
  // within 4 sqrt(2/N) = 0.013.
  NormalGenerator m(42);
  double sum = 0, sq = 0;
  const int N = 200000;
  for (int i = 0; i < N; ++i) {
    const double v = m.nextNormal();
    sum += v;
    sq += v * v;
  }
  CHECK(std::abs(sum / N) < 0.009);
  CHECK(std::abs(sq / N - 1.0) < 0.013);
}

TEST_CASE("the sensor quantizes, adds seeded noise and delays by one sample") {
  MeasurementOptions mo;
  mo.angle_quantum_rad = 1e-3;
  Sensor q(mo);
  JointState<double> x;
  x.theta = Vec(0.12345, -0.0004, 0.0006);
  const JointState<double> m = q.measure(x);
  CHECK(m.theta(0) == Approx(0.123).epsilon(1e-12));
  CHECK(m.theta(1) == 0.0);
  CHECK(m.theta(2) == Approx(0.001).epsilon(1e-12));
  MeasurementOptions d;
  d.one_sample_delay = true;
  Sensor delay(d);
  JointState<double> a, b;
  a.theta = Vec(1, 2, 3);
  b.theta = Vec(4, 5, 6);
  CHECK(delay.measure(a).theta == a.theta);  // k = 0 sees t_0
  CHECK(delay.measure(b).theta == a.theta);  // k = 1 sees t_0
  CHECK(delay.measure(a).theta == b.theta);
  // Noisy runs: equal seeds give equal traces, other seeds other traces.
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.05;
  o.measurement.angle_noise_std_rad = 1e-4;
  o.measurement.rate_noise_std_rad_s = 1e-2;
  const ScenarioResult r1 = runScenario(o), r2 = runScenario(o);
  o.measurement.seed = 2;
  const ScenarioResult r3 = runScenario(o);
  CHECK(r1.rows.back().theta == r2.rows.back().theta);
  CHECK(r1.rows.back().theta != r3.rows.back().theta);
}

namespace {
/// Replays a stored trace through a fresh controller of type C built from
/// the options the runner should have used, and returns the largest
/// difference to the trace's u (0 when the runner drove exactly that
/// controller with the true state).
template <class C>
double replayDifference(const ScenarioResult& r, const ScenarioOptions& o, typename C::Options c) {
  c.dt_s = o.dt_s;
  c.model = o.plant.params;  // controller_model_from_plant, model_scale 1
  c.allocation = o.allocation;
  C ctrl(c);
  ctrl.reset(r.rows.front().theta);
  double d = 0;
  for (const TraceRow& row : r.rows) {
    JointState<double> x;
    x.theta = row.theta;
    x.omega = row.omega;
    const Vec u = ctrl.step(x, o.reference.evaluate(row.t_s));
    d = std::max(d, (u - row.u).cwiseAbs().maxCoeff());
  }
  return d;
}
}  // namespace

TEST_CASE("the runner drives the selected controller with the scenario's dt, model and allocation") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.6;
  o.dt_s = 0.5e-3;  // not the controllers' default: the runner must put it in
  double worst_max_error_deg = 0;
  // Every controller of the registry, so that a new one is covered here too.
  fingersmc::forEachType(fingersmc::ControllerTypes<double>{}, [&](auto tag) {
    using C = typename decltype(tag)::type;
    o.controller = typename C::Options{};
    const ScenarioResult r = runScenario(o);
    // Exact replay: the same arithmetic on the same inputs, so 0 up to
    // nothing; 1e-15 N m allows for nothing but a reordering by the compiler.
    const double d = replayDifference<C>(r, o, std::get<typename C::Options>(o.controller));
    INFO("controller " << controllerName(o.controller));
    CHECK(d <= 1e-15);
    CHECK(r.controller_faults == 0);
    // Every baseline tracks (stable loop): within 5 deg on every joint.
    const TrackingSummary s = summarize(r, o.plant.fault.time_s);
    CHECK(s.max_error_deg.maxCoeff() < 5.0);
    worst_max_error_deg = std::max(worst_max_error_deg, s.max_error_deg.maxCoeff());
    // ctc and pid have no sliding variable: the row holds Lambda e + e'.
    const TraceRow& row = r.rows[100];
    const Vec sigma = 50.0 * (row.theta_ref - row.theta) + (o.reference.evaluate(row.t_s).omega - row.omega);
    CHECK((row.sigma - sigma).norm() <= 1e-9 * (1 + sigma.norm()));
  });
  CHECK(worst_max_error_deg > 0.0);
}

TEST_CASE("a run that leaves the physical range stops with the sample, time, joint and angle") {
  ScenarioOptions o = defaultScenario(paperReference());
  // Without the filter (T = 0) the paper's controller feeds u_{k-1} back
  // unfiltered and the sampled loop spins the finger.
  std::get<fingersmc::SlidingModeController<double>::Options>(o.controller).filter_tau_s = 0.0;
  std::vector<TraceRow> rows;
  bool stopped = false;
  try {
    runScenario(o, [&rows](const TraceRow& r) { rows.push_back(r); });
  } catch (const DivergenceError& e) {
    stopped = true;
    INFO(e.what());
    CHECK(e.kind() == DivergenceKind::angle);
    CHECK(e.flagName() == "DIVERGED");
    REQUIRE(e.joint() >= 0);
    // The sink got every row up to and including the one that diverged.
    REQUIRE(static_cast<long>(rows.size()) == e.sample() + 1);
    CHECK(e.time_s() == rows.back().t_s);
    CHECK(e.value() == rows.back().theta(e.joint()));
    CHECK(std::abs(e.value()) > 2 * 3.141592653589793);
    for (std::size_t k = 0; k + 1 < rows.size(); ++k)
      CHECK(rows[k].theta.cwiseAbs().maxCoeff() <= 2 * 3.141592653589793);
    const std::string what = e.what();
    CHECK(what.find("sample " + std::to_string(e.sample())) != std::string::npos);
    CHECK(what.find(e.joint() == 0 ? "MCP" : (e.joint() == 1 ? "PIP" : "DIP")) != std::string::npos);
  }
  CHECK(stopped);
  // The same run with the bound lifted goes further than where it stopped.
  o.divergence.max_abs_angle_rad = std::numeric_limits<double>::infinity();
  long rows_unbounded = 0;
  try {
    runScenario(o, [&rows_unbounded](const TraceRow&) { ++rows_unbounded; });
  } catch (const SimulationError&) {
  }
  CHECK(rows_unbounded > static_cast<long>(rows.size()));
}

TEST_CASE("a controller that rejects every measurement stops the run after the configured count") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.3;
  o.plant.integrator = Integrator::erk;
  o.measurement.angle_noise_std_rad = 1e308;  // every measurement absurd: every step faults
  o.divergence.max_consecutive_faults = 40;
  long rows = 0;
  bool stopped = false;
  try {
    runScenario(o, [&rows](const TraceRow&) { ++rows; });
  } catch (const DivergenceError& e) {
    stopped = true;
    CHECK(e.kind() == DivergenceKind::faulting);
    CHECK(e.sample() == 39);  // faults from k = 0: the 40th is at k = 39
    CHECK(e.value() == 40.0);
    CHECK(rows == 40);
  }
  CHECK(stopped);
}

TEST_CASE("divergence bounds are validated by name") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.divergence.max_abs_angle_rad = std::numeric_limits<double>::quiet_NaN();
  o.divergence.max_consecutive_faults = -1;
  const std::string text = describe(ScenarioOptions::validate(o));
  CHECK(text.find("divergence.max_abs_angle_rad") != std::string::npos);
  CHECK(text.find("divergence.max_consecutive_faults") != std::string::npos);
  o.divergence.max_abs_angle_rad = 0.0;
  o.divergence.max_consecutive_faults = 0;
  CHECK(describe(ScenarioOptions::validate(o)).find("max_consecutive_faults") == std::string::npos);
  CHECK(describe(ScenarioOptions::validate(o)).find("divergence.max_abs_angle_rad") != std::string::npos);
}

TEST_CASE("a float controller sees the state rounded to float and drives the double plant") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.6;
  const ScenarioResult dbl = runScenario(o);
  o.controller_scalar = ControllerScalar::float32;
  REQUIRE(ScenarioOptions::validate(o).ok());
  const ScenarioResult flt = runScenario(o);
  // Replay: a float controller built here by hand from the paper defaults,
  // fed the trace's true state rounded to float, gives the trace's u bit
  // for bit (a perfect sensor; the runner rounds exactly so).
  fingersmc::SlidingModeController<float>::Options fo;
  fo.model = o.plant.params.cast<float>();
  fingersmc::SlidingModeController<float> c(fo);
  c.reset(flt.rows.front().theta.cast<float>());
  long differing = 0;
  for (const TraceRow& row : flt.rows) {
    const auto ref = o.reference.evaluate(row.t_s);
    const JointState<float> x{row.theta.cast<float>(), row.omega.cast<float>()};
    differing += c.step(x, ref.cast<float>()).cast<double>() == row.u ? 0 : 1;
  }
  CHECK(differing == 0);
  // float against double: the same run to float precision, but not the
  // same numbers (so the float path is really taken).
  const TrackingSummary sd = summarize(dbl, o.plant.fault.time_s), sf = summarize(flt, o.plant.fault.time_s);
  CHECK((sd.max_error_deg - sf.max_error_deg).cwiseAbs().maxCoeff() < 1e-3);
  CHECK(dbl.rows.back().theta != flt.rows.back().theta);
}

TEST_CASE("a float controller's options are validated in float") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.dt_s = 1e-46;  // a positive double that is 0 in float
  o.duration_s = 1e-44;
  o.max_samples = 1000;
  REQUIRE(describe(ScenarioOptions::validate(o)).find("smc.dt_s") == std::string::npos);
  o.controller_scalar = ControllerScalar::float32;
  CHECK(describe(ScenarioOptions::validate(o)).find("smc.dt_s") != std::string::npos);
}

TEST_CASE("an external controller in the loop gives the trace of the same controller inside") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.6;
  const ScenarioResult inside = runScenario(o);
  // The paper's controller, stepped by hand as a firmware target would.
  fingersmc::SlidingModeController<double>::Options so;
  so.model = o.plant.params;
  fingersmc::SlidingModeController<double> c(so);
  std::vector<long> ticks;
  const auto external = [&](long k, const JointState<double>& x,
                            const fingersmc::ReferenceSample<double>& ref) {
    ticks.push_back(k);
    if (k == 0) c.reset(x.theta);
    ExternalStep out;
    out.u = c.step(x, ref, out.forces);
    out.sigma = c.sigma();
    out.u_eq_hat = c.uEqHat();
    out.fault = c.fault();
    return out;
  };
  std::vector<TraceRow> rows;
  const ScenarioResult outside = runScenario(
      o, [&rows](const TraceRow& r) { rows.push_back(r); }, external);
  REQUIRE(rows.size() == inside.rows.size());
  REQUIRE(static_cast<long>(ticks.size()) == outside.row_count);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    CHECK(ticks[k] == static_cast<long>(k));
    CHECK(rows[k].theta == inside.rows[k].theta);
    CHECK(rows[k].u == inside.rows[k].u);
    CHECK(rows[k].forces.flexor == inside.rows[k].forces.flexor);
    CHECK(rows[k].sigma == inside.rows[k].sigma);
  }
  CHECK(outside.stats.steps == inside.stats.steps);
  // A failing link ends the run: the exception propagates after the rows so far.
  long delivered = 0;
  const auto broken = [&](long k, const JointState<double>& x,
                          const fingersmc::ReferenceSample<double>& ref) {
    if (k == 5) throw std::runtime_error("link lost at sample 5");
    return external(k, x, ref);
  };
  CHECK_THROWS_WITH(runScenario(
                        o, [&delivered](const TraceRow&) { ++delivered; }, broken),
                    "link lost at sample 5");
  CHECK(delivered == 5);
}
