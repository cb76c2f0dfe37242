// SPDX-License-Identifier: BSD-3-Clause
// finger_sim: runs the paper scenario (spec 7) or a variant of it, writes
// the trace CSV and prints a summary. Every error is caught here:
// exit 0 on success, 2 for bad input (one line naming the flag, file, line
// or field), 1 when the simulation or the writing fails.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "cli_options.hpp"
#include "cli_text.hpp"
#include "exit_status.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "fingersmc/sim/simulation_error.hpp"
#include "library_refusal.hpp"
#include "summary.hpp"
#include "trace_writer.hpp"

namespace {

namespace sim = fingersmc::sim;
using finger_sim::CliOptions;
using finger_sim::UsageError;

sim::ScenarioOptions scenarioOf(const CliOptions& c,
                                const fingersmc::PolynomialReference<double>& reference) {
  sim::ScenarioOptions o = sim::defaultScenario(reference);
  o.duration_s = c.duration_s;
  o.dt_s = c.dt_s;
  o.max_samples = finger_sim::kMaxSamples;
  o.controller = c.controller;  // its gains set by the generated gain options
  o.model_scale = c.model_scale;
  // The controller's model copies the plant's (spec 7), gravity included.
  o.plant.params.gravity_mps2 = c.gravity_mps2;
  o.plant.integrator = c.integrator;
  if (c.rtol) o.plant.rtol = *c.rtol;
  if (c.atol) o.plant.atol = *c.atol;
  o.plant.erk_fixed_steps_per_sample = c.erk_fixed_steps;
  o.plant.fault.enabled = c.fault_enabled;
  o.plant.fault.mu_Nm = c.fault_mu_Nm;
  o.plant.fault.time_s = c.fault_time_s;
  o.plant.fault.model = c.friction;
  return o;
}

/// The first issue of a failed validation as one line naming its flag.
[[noreturn]] void reportInvalid(const fingersmc::ValidationReport& report) {
  if (std::string(report[0].field) == "controller") {
    // The value is the enum's number, of no use to the user.
    throw UsageError(std::string("--controller: ") + report[0].problem);
  }
  throw UsageError(fingersmc::cli::refusalLine(finger_sim::simOptionInfos(), report));
}

finger_sim::TraceRow traceRowOf(const sim::TraceRow& r) {
  finger_sim::TraceRow out{};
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

int run(int argc, char** argv) {
  CliOptions cli;
  if (finger_sim::parseCommandLine(argc, argv, cli) == finger_sim::ParseOutcome::exit_success) return 0;

  const fingersmc::io::ReferenceData data = fingersmc::io::readReferenceCsv(cli.reference_path);
  const fingersmc::io::ReferenceFit fit = fingersmc::io::fitReference(data, cli.fit_order);

  const sim::ScenarioOptions options = scenarioOf(cli, fit.polynomial);
  // A controller the build lacks is refused by validate() as "controller".
  const fingersmc::ValidationReport report = sim::ScenarioOptions::validate(options);
  if (!report.ok()) reportInvalid(report);

  // Opened before the run: a bad --out fails at once, not after the run.
  finger_sim::TraceWriter writer(cli.out_path, "--out");
  const double fault_from_s =
      cli.fault_enabled && cli.fault_mu_Nm > 0.0 ? cli.fault_time_s : std::numeric_limits<double>::infinity();
  sim::TrackingAccumulator tracking(fault_from_s);

  const auto start = std::chrono::steady_clock::now();
  const sim::ScenarioResult result = sim::runScenario(options, [&](const sim::TraceRow& row) {
    writer.write(traceRowOf(row));
    tracking.add(row);
  });
  writer.commit();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!cli.quiet) {
    finger_sim::RunFacts facts;
    facts.cli = &cli;
    facts.options = &options;
    facts.reference_samples = static_cast<long>(data.t_s.size());
    facts.fit_rms_residual_rad = fit.rms_residual_rad;
    facts.fault_from_s = fault_from_s;
    facts.rows_written = writer.rows();
    facts.wall_time_s = wall_s;
    // With the trace on standard output the summary goes to stderr.
    finger_sim::printSummary(writer.toStandardOutput() ? std::cerr : std::cout, facts, result,
                             tracking.summary());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A simulation that fails is 1 with its reason; options the runner
  // refuses although they validated are bad input.
  return fingersmc::cli::exitStatus(
      "finger_sim", [&] { return run(argc, argv); },
      [](const std::exception& e) -> std::optional<std::pair<int, std::string>> {
        if (dynamic_cast<const sim::SimulationError*>(&e))
          return {{1, std::string("simulation failed: ") + e.what()}};
        if (dynamic_cast<const std::invalid_argument*>(&e)) return {{2, e.what()}};
        return std::nullopt;
      });
}
