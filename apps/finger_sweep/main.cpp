// SPDX-License-Identifier: BSD-3-Clause
// finger_sweep: Monte Carlo robustness sweep. Draws N scenarios
// from the given ranges by a seed, runs them over threads and writes one
// CSV summary row per run. Every error is caught here: exit 0 on success,
// 2 for bad input (one line naming the flag or file:line:field), 1 when
// writing fails.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "atomic_output.hpp"
#include "cli_text.hpp"
#include "exit_status.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/simulation_error.hpp"
#include "library_refusal.hpp"
#include "sweep_csv.hpp"
#include "sweep_options.hpp"
#include "sweep_runner.hpp"

namespace {

namespace sim = fingersmc::sim;
using finger_sweep::SweepOptions;
using finger_sweep::SweepRow;
using finger_sweep::UsageError;

/// Checks the scenarios the ranges can produce before anything runs: the
/// first run's draws with every range at its minimum and at its maximum.
void validateScenarios(const SweepOptions& options, const fingersmc::PolynomialReference<double>& reference) {
  finger_sweep::RunDraw draw = finger_sweep::drawRun(options.ranges, options.seed, 0);
  for (int corner = 0; corner < 2; ++corner) {
    const auto& r = options.ranges;
    auto pick = [corner](const finger_sweep::Range& range) { return corner == 0 ? range.min : range.max; };
    const double scale = corner == 0 ? 1.0 - r.model_error_fraction : 1.0 + r.model_error_fraction;
    for (fingersmc::JointVector<double>* v :
         {&draw.mass_scale, &draw.inertia_scale, &draw.length_scale, &draw.viscous_scale}) {
      v->setConstant(scale);
    }
    draw.fault_mu_Nm = pick(r.fault_mu_Nm);
    draw.fault_time_s = pick(r.fault_time_s);
    draw.angle_noise_std_rad = pick(r.angle_noise_std_rad);
    draw.rate_noise_std_rad_s = pick(r.rate_noise_std_rad_s);
    draw.angle_quantum_rad = pick(r.angle_quantum_rad);
    if (r.force_limited) draw.force_limit_N = pick(r.force_limit_N);
    const sim::ScenarioOptions o = finger_sweep::scenarioForRun(options, reference, draw);
    const fingersmc::ValidationReport report = sim::ScenarioOptions::validate(o);
    if (!report.ok()) {
      const std::string field = report[0].field;
      if (field == "controller") {
        throw UsageError(std::string("--controller: ") + fingersmc::cli::controllerName(options.controller) +
                         ": " + report[0].problem);
      }
      // A field an option sets is named by its flag; the others (a drawn
      // model out of the library's bounds) by the scenario's field.
      if (!fingersmc::cli::flagOfField(finger_sweep::sweepOptionInfos(), field).empty()) {
        throw UsageError(fingersmc::cli::refusalLine(finger_sweep::sweepOptionInfos(), report));
      }
      throw UsageError("the scenario does not validate: " + sim::describe(report));
    }
  }
}

void printProgress(long done, long total, double elapsed_s) {
  const double left =
      done > 0 ? elapsed_s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\rfinger_sweep: %ld/%ld runs, %.0f s, about %.0f s left   ", done, total, elapsed_s,
               left);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

void printSummary(std::FILE* to, const SweepOptions& o, const std::vector<SweepRow>& rows, double wall_s) {
  long within = 0, failed = 0;
  std::vector<double> max_err[fingersmc::kJoints];
  for (const SweepRow& r : rows) {
    within += r.within_bounds ? 1 : 0;
    if (r.status != "ok") {
      ++failed;
      continue;
    }
    for (int i = 0; i < fingersmc::kJoints; ++i) max_err[i].push_back(r.summary.max_error_deg(i));
  }
  const double n = static_cast<double>(rows.size());
  std::fprintf(to, "finger_sweep: %zu runs of %s (%s, %d threads) in %.2f s (%.1f runs/s)\n", rows.size(),
               fingersmc::cli::controllerName(o.controller), fingersmc::cli::integratorName(o.integrator),
               o.threads, wall_s, n / wall_s);
  std::fprintf(to, "  within the bounds (%g, %g, %g deg): %ld of %zu (%.1f %%); runs that failed: %ld\n",
               o.bounds_deg(0), o.bounds_deg(1), o.bounds_deg(2), within, rows.size(),
               100.0 * static_cast<double>(within) / n, failed);
  const char* names[] = {"MCP", "PIP", "DIP"};
  for (int i = 0; i < fingersmc::kJoints; ++i) {
    std::vector<double>& v = max_err[i];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    auto q = [&v](double p) {
      return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
    };
    std::fprintf(to, "  %s max error [deg]: median %.4g, 95th percentile %.4g, worst %.4g\n", names[i],
                 q(0.5), q(0.95), v.back());
  }
  std::fprintf(to, "  wrote %s\n", o.out_path.c_str());
}

int run(int argc, char** argv) {
  SweepOptions options;
  if (finger_sweep::parseCommandLine(argc, argv, options) == finger_sweep::ParseOutcome::exit_success)
    return 0;
  // The destination first: an unwritable --out is found before any work.
  fingersmc::cli::AtomicOutput out(options.out_path, "--out");
  const fingersmc::io::ReferenceData data = fingersmc::io::readReferenceCsv(options.reference_path);
  const fingersmc::PolynomialReference<double> reference = fingersmc::io::fitReference(data).polynomial;
  validateScenarios(options, reference);

  const bool show_progress = ::isatty(STDERR_FILENO) == 1;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<SweepRow> rows = finger_sweep::runSweep(
      options, reference, show_progress ? finger_sweep::ProgressFn(printProgress) : nullptr);
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - start;

  std::string text = finger_sweep::csvHeader() + "\n";
  text.reserve(text.size() + rows.size() * 700);
  for (const SweepRow& r : rows) {
    text += finger_sweep::csvRow(r, options.controller);
    text += '\n';
  }
  out.write(text);
  out.commit();
  // With the CSV on standard output the summary goes to stderr.
  if (!options.quiet) printSummary(out.toStandardOutput() ? stderr : stdout, options, rows, wall.count());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return fingersmc::cli::exitStatus("finger_sweep", [&] { return run(argc, argv); });
}
