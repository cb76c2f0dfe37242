// SPDX-License-Identifier: BSD-3-Clause
// finger_sim: runs the paper scenario (spec 7) or a variant of it, writes
// the trace CSV and prints a summary; with --pil the controller runs as
// firmware (pil_run.hpp). Every error is caught here:
// exit 0 on success, 2 for bad input (one line naming the flag, file, line
// or field), 1 when the simulation or the writing fails.
#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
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
#include "pil_run.hpp"
#include "scenario_setup.hpp"
#include "summary.hpp"
#include "trace_writer.hpp"

namespace {

namespace sim = fingersmc::sim;
using finger_sim::CliOptions;
using finger_sim::UsageError;

/// Runs `simulate`; when it fails and --keep-partial is given, the rows
/// written so far are committed before the failure is reported.
template <class Simulate>
sim::ScenarioResult runKeepingPartial(const CliOptions& cli, finger_sim::TraceWriter& writer,
                                      Simulate&& simulate) {
  try {
    return simulate();
  } catch (const sim::SimulationError&) {
    if (cli.keep_partial) writer.commit();
    throw;
  }
}

/// The run itself: on the host, or with --pil on the firmware (one more
/// trace column, the firmware's step time).
sim::ScenarioResult runLoop(const CliOptions& cli, const sim::ScenarioOptions& options,
                            finger_sim::TraceWriter& writer, sim::TrackingAccumulator& tracking,
                            std::optional<finger_sim::PilFacts>& pil) {
  if (cli.pil == finger_sim::PilTarget::none) {
    return sim::runScenario(options, [&](const sim::TraceRow& row) {
      writer.write(finger_sim::traceRowOf(row));
      tracking.add(row);
    });
  }
  pil.emplace();
  return finger_sim::runPil(
      cli, options,
      [&](const sim::TraceRow& row, double step_cycles) {
        writer.write(finger_sim::traceRowOf(row), step_cycles);
        tracking.add(row);
      },
      *pil);
}

int run(int argc, char** argv) {
  CliOptions cli;
  if (finger_sim::parseCommandLine(argc, argv, cli) == finger_sim::ParseOutcome::exit_success) return 0;
  if (cli.pil != finger_sim::PilTarget::none) finger_sim::preparePil(cli);

  const fingersmc::io::ReferenceData data = fingersmc::io::readReferenceCsv(cli.reference_path);
  const fingersmc::io::ReferenceFit fit = fingersmc::io::fitReference(data, cli.fit_order);

  const sim::ScenarioOptions options = finger_sim::scenarioOf(cli, fit.polynomial);
  finger_sim::checkScenario(options);

  // Opened before the run: a bad --out fails at once, not after the run.
  finger_sim::TraceWriter writer(cli.out_path, "--out",
                                 cli.pil != finger_sim::PilTarget::none ? finger_sim::kPilCycleColumn : "");
  const double fault_from_s = finger_sim::faultFromSeconds(cli);
  sim::TrackingAccumulator tracking(fault_from_s);

  const auto start = std::chrono::steady_clock::now();
  std::optional<finger_sim::PilFacts> pil;
  const sim::ScenarioResult result =
      runKeepingPartial(cli, writer, [&] { return runLoop(cli, options, writer, tracking, pil); });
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
    facts.pil = pil ? &*pil : nullptr;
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
        if (auto link = finger_sim::classifyPilFailure(e)) return link;
        if (dynamic_cast<const sim::SimulationError*>(&e))
          return {{1, std::string("simulation failed: ") + e.what()}};
        if (dynamic_cast<const std::invalid_argument*>(&e)) return {{2, e.what()}};
        return std::nullopt;
      });
}
