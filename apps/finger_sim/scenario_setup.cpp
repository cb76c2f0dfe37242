// SPDX-License-Identifier: BSD-3-Clause
#include "scenario_setup.hpp"

#include <limits>
#include <string>

#include "library_refusal.hpp"

namespace finger_sim {

namespace sim = fingersmc::sim;

sim::ScenarioOptions scenarioOf(const CliOptions& c,
                                const fingersmc::PolynomialReference<double>& reference) {
  sim::ScenarioOptions o = sim::defaultScenario(reference);
  o.duration_s = c.duration_s;
  o.dt_s = c.dt_s;
  o.max_samples = kMaxSamples;
  o.controller = c.controller;  // its gains set by the generated gain options
  o.model_scale = c.model_scale;
  o.controller_scalar = c.controller_scalar;
  o.divergence = c.divergence;
  // The controller's model copies the plant's (spec 7), gravity included.
  o.plant.params.gravity_mps2 = c.gravity_mps2;
  o.plant.integrator = c.integrator;
  if (c.rtol) o.plant.rtol = *c.rtol;
  if (c.atol) o.plant.atol = *c.atol;
  o.plant.erk_fixed_steps_per_sample = c.erk_fixed_steps;
  o.plant.etd_steps_per_sample = c.etd_steps;
  o.plant.fault.enabled = c.fault_enabled;
  o.plant.fault.mu_Nm = c.fault_mu_Nm;
  o.plant.fault.time_s = c.fault_time_s;
  o.plant.fault.model = c.friction;
  return o;
}

void checkScenario(const sim::ScenarioOptions& options) {
  // A controller the build lacks is refused by validate() as "controller".
  const fingersmc::ValidationReport report = sim::ScenarioOptions::validate(options);
  if (report.ok()) return;
  if (std::string(report[0].field) == "controller") {
    // The value is the enum's number, of no use to the user.
    throw UsageError(std::string("--controller: ") + report[0].problem);
  }
  throw UsageError(fingersmc::cli::refusalLine(simOptionInfos(), report));
}

TraceRow traceRowOf(const sim::TraceRow& r) {
  TraceRow out{};
  std::size_t k = 0;
  out[k++] = r.t_s;
  auto put3 = [&](const fingersmc::JointVector<double>& v) {
    for (int i = 0; i < 3; ++i) out[k++] = v(i);
  };
  put3(r.theta_ref);
  put3(r.theta);
  put3(r.omega);
  put3(r.sigma);
  put3(r.u);
  put3(r.u_eq_hat);
  put3(r.forces.flexor);
  put3(r.forces.extensor);
  out[k++] = r.tip_m(0);
  out[k++] = r.tip_m(1);
  out[k++] = r.tau_fault_2_Nm;
  return out;
}

double faultFromSeconds(const CliOptions& c) {
  return c.fault_enabled && c.fault_mu_Nm > 0.0 ? c.fault_time_s : std::numeric_limits<double>::infinity();
}

}  // namespace finger_sim
