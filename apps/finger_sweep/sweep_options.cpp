// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_options.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <thread>

#include "atomic_output.hpp"
#include "cli_text.hpp"
#include "shipped_data.hpp"

#ifndef FINGERSMC_VERSION
#define FINGERSMC_VERSION "unknown"
#endif

namespace finger_sweep {
namespace {

namespace cli = fingersmc::cli;
namespace sim = fingersmc::sim;
using cli::Domain;
using cli::Group;
using cli::member;
using cli::RawValues;
using Option = cli::Option<SweepOptions>;

const char* kHelpFooter = R"(
DEFAULT REFERENCE
  Without --reference, finger_sweep uses index_finger_closing.csv from
  <prefix>/share/fingersmc/ next to an installed executable (<prefix>/bin),
  else from the source tree's data/ folder it was built from.

SUMMARY CSV
  One CSV row per run, in run order, written to a temporary file in the
  folder of --out and renamed when the sweep ends: a failed sweep leaves no
  partial file and keeps an earlier one (--out - writes to standard output
  when the sweep ends). The same --seed and flags give the same file byte
  for byte, whatever --threads. Columns: run, run_seed, controller, then the
  drawn values (mass_scale_1..3, inertia_scale_1..3, length_scale_1..3,
  viscous_scale_1..3, fault_mu_Nm, fault_time_s, angle_noise_std_rad,
  rate_noise_std_rad_s, angle_quantum_rad, delay, force_limit_N), then
  status (ok, or the integrator's failure flag), max_error_deg_1..3,
  rms_error_deg_1..3, max_error_after_fault_deg_1..3, peak_flexor_N_1..3,
  peak_extensor_N_1..3, within_bounds (1: every joint's max error within
  --bounds), controller_faults, clipped_samples and the solver statistics
  steps, rhs_evals, error_test_failures, root_events, stick_events,
  slip_events, max_steps_in_sample. Index 1 is MCP, 2 PIP, 3 DIP. Errors e =
  theta_ref - theta of the true plant state, every row. With etd, a run whose
  finger flails (ETD hands it to adaptive ERK partway) is redone from its start
  by adaptive ERK at the same rtol, and its row is the redone run's.

PROGRESS
  On a terminal, stderr shows the runs done and the time left.

JOURNAL, RESUME AND SHARDS
  Each finished run is appended to OUT.journal (a header naming the sweep,
  then one checksummed record per run, synced to disk about once a second),
  removed when the file is written. SIGINT or SIGTERM stops the sweep: the
  runs under way are dropped, the journal is kept, and the same command with
  --resume continues it. A journal of other flags or another seed is refused
  with the flag that differs; a torn or damaged last record is dropped and
  its run redone; damage before the last record is refused. Without
  --resume an existing journal is refused, so that no finished run is lost.
  'finger_sweep merge OUT SHARD...' (see 'finger_sweep merge --help') joins
  the --shard files of one sweep, checking that they tile it. With --out -
  there is no journal (nothing to resume).

EXIT STATUS
  0 success (runs whose integrator failed are rows with their status), 2 bad
  input (one line on stderr naming the flag or file), 1 writing failed, 130
  or 143 stopped by SIGINT or SIGTERM (the journal kept).
)";

const cli::ProgramText& program() {
  static const cli::ProgramText text{
      "finger_sweep", FINGERSMC_VERSION,
      "Monte Carlo robustness sweep of the finger_sim scenario. Runs N closed-loop scenarios with the "
      "controller's model, the fault, the sensor and the tendon limits drawn from the given ranges by a "
      "seed, and writes one CSV summary row per run.",
      kHelpFooter, false};
  return text;
}

/// A fixed value or a uniform range of one drawn quantity.
template <class Get>
Option range(const char* key, const char* metavar, Get get, const Domain& d, Group g) {
  return cli::rangeOption<SweepOptions>(key, metavar, get, d)
      .group(g)
      .detail(", fixed or uniform in [MIN, MAX]");
}

void addRunRows(cli::OptionTable<SweepOptions>& t) {
  t.add(cli::referenceOption<SweepOptions>());
  t.add(cli::durationOption<SweepOptions>());
  t.add(cli::dtOption<SweepOptions>());
  t.add(cli::wholeOption<SweepOptions>("runs", "N", member(&SweepOptions::runs), 1L, kMaxRuns)
            .summary("Number of runs"));
  t.add(cli::wholeOption<SweepOptions>("first-run", "K", member(&SweepOptions::first_run), 0L, kMaxFirstRun)
            .summary(
                "Index of the first run: runs K..K+N-1 are drawn exactly as in a sweep from 0 (to redo one "
                "run, or to split a sweep over machines)"));
  t.add(cli::wholeOption<SweepOptions>("seed", "S", member(&SweepOptions::seed), std::uint64_t{0},
                                       std::numeric_limits<std::uint64_t>::max())
            .summary("Seed of the sweep"));
  t.add(cli::wholeOption<SweepOptions>("threads", "N", member(&SweepOptions::threads), 1, 1024)
            .summary("Worker threads")
            .detail("; the file does not depend on it")
            .defaultText("the number of hardware threads"));
  t.add(cli::maxAngleOption<SweepOptions>().summary(
      "A run whose joint angle leaves [-RAD, RAD] has diverged: it stops, its row says diverged"));
  t.add(cli::maxFaultsOption<SweepOptions>().summary(
      "A run whose controller rejects N measurements in a row has diverged (its row says so); 0: no limit"));
}

void addModelRows(cli::OptionTable<SweepOptions>& t) {
  t.add(cli::controllerOption<SweepOptions>());
  t.add(
      cli::numberOption<SweepOptions>(
          "model-error", "F", [](auto& o) -> auto& { return o.ranges.model_error_fraction; },
          Domain::interval(Domain::Sign::any, 0.0, 1.0, false))
          .group(Group::controller)
          .summary("Each mass, inertia, length and viscous friction of the controller's model is the plant's "
                   "times 1 + U(-F, F), independently per link (lengths move the centre of mass and the "
                   "tendon attachment with them)"));
  t.add(cli::integratorOption<SweepOptions>());
  t.add(cli::rtolOption<SweepOptions>()
            .defaultText(cli::compactNumber(kSweepErkRtol) + " with adaptive erk and etd, " +
                         cli::compactNumber(sim::PlantOptions{}.rtol) + " with cvode")
            .note("finger_sweep's; docs/robustness.md, section 6"));
  t.add(cli::atolOption<SweepOptions>());
  t.add(cli::erkStepsOption<SweepOptions>());
  t.add(cli::etdStepsOption<SweepOptions>());
}

void addDrawRows(cli::OptionTable<SweepOptions>& t) {
  const Domain nonneg = Domain::nonNegative();
  t.add(range(
            "fault-mu", "NM|MIN,MAX", [](auto& o) -> auto& { return o.ranges.fault_mu_Nm; }, nonneg,
            Group::fault)
            .summary("PIP Coulomb friction of the fault")
            .unit("N m")
            .note("spec 7")
            .fields({"plant.fault.mu_Nm"}));
  t.add(range(
            "fault-time", "S|MIN,MAX", [](auto& o) -> auto& { return o.ranges.fault_time_s; }, nonneg,
            Group::fault)
            .summary("Time the fault switches on")
            .unit("s")
            .note("paper section 4")
            .fields({"plant.fault.time_s"}));
  t.add(cli::noFaultOption<SweepOptions>());
  t.add(range(
            "angle-noise", "STD|MIN,MAX", [](auto& o) -> auto& { return o.ranges.angle_noise_std_rad; },
            nonneg, Group::sensor)
            .summary("Standard deviation of Gaussian noise on each measured angle")
            .unit("rad"));
  t.add(range(
            "rate-noise", "STD|MIN,MAX", [](auto& o) -> auto& { return o.ranges.rate_noise_std_rad_s; },
            nonneg, Group::sensor)
            .summary("Standard deviation of Gaussian noise on each measured rate")
            .unit("rad/s"));
  t.add(range(
            "quantum", "Q|MIN,MAX", [](auto& o) -> auto& { return o.ranges.angle_quantum_rad; }, nonneg,
            Group::sensor)
            .summary("Encoder resolution: measured angles rounded to multiples of Q (0: none)")
            .unit("rad"));
  t.add(cli::numberOption<SweepOptions>(
            "delay-probability", "P", [](auto& o) -> auto& { return o.ranges.delay_probability; },
            Domain::interval(Domain::Sign::any, 0.0, 1.0, true))
            .group(Group::sensor)
            .summary("Probability that a run has a one-sample measurement delay"));
  Option limit = range(
                     "force-limit", "F|MIN,MAX", [](auto& o) -> auto& { return o.ranges.force_limit_N; },
                     Domain::positive(), Group::sensor)
                     .summary(
                         "Upper limit of every tendon force; the plant is then driven by the allocated "
                         "(limited) tendon forces")
                     .unit("N")
                     .defaultText("no limit");
  limit.apply = [apply = limit.apply](const cli::RawValue& r, SweepOptions& o) {
    apply(r, o);
    o.ranges.force_limited = true;
  };
  t.add(std::move(limit));
}

/// --shard K/N against --runs (every slice must hold a run; --runs is
/// applied first, as an earlier row).
Shard parseShard(const cli::RawValue& r, long runs) {
  const std::string t = cli::trimmed(r.text);
  const std::size_t slash = t.find('/');
  if (slash == std::string::npos) cli::fail(r.source, "expected K/N, e.g. 0/4 (got " + cli::quoted(t) + ")");
  Shard s;
  s.count = static_cast<long>(cli::parseWhole(cli::RawValue{t.substr(slash + 1), r.source}, 1, kMaxRuns));
  s.index = static_cast<long>(cli::parseWhole(cli::RawValue{t.substr(0, slash), r.source}, 0, s.count - 1));
  if (s.count > runs) {
    cli::fail(r.source, std::to_string(s.count) + " slices of " + std::to_string(runs) +
                            (runs == 1 ? " run" : " runs") + " leave some empty (N must be at most --runs)");
  }
  return s;
}

// Interruption and batch schedulers (sweep_journal.hpp, sweep_shard.hpp).
void addInterruptionRows(cli::OptionTable<SweepOptions>& t) {
  t.add(cli::switchOption<SweepOptions>("resume", member(&SweepOptions::resume))
            .group(Group::run)
            .summary(
                "Continue an interrupted sweep from the journal next to --out (OUT.journal), given the same "
                "flags: journaled runs are kept, the others run, and the file is the one an uninterrupted "
                "sweep writes. No journal: the sweep starts from its first run; --out complete and no "
                "journal: nothing to do (exit 0)"));
  Option shard;
  shard.info.key = "shard";
  shard.info.metavar = "K/N";
  shard.apply = [](const cli::RawValue& r, SweepOptions& o) { o.shard = parseShard(r, o.runs); };
  t.add(std::move(shard)
            .group(Group::run)
            .summary(
                "Run slice K (0..N-1) of N of the sweep's runs, N <= --runs: contiguous runs, slice sizes "
                "within one of each other. The file starts with a '# finger_sweep-shard-1' line naming the "
                "sweep and the slice; 'finger_sweep merge OUT SHARD...' joins the slices into the "
                "one-machine file")
            .defaultText("the whole sweep"));
}

cli::OptionTable<SweepOptions> makeTable() {
  cli::OptionTable<SweepOptions> t;
  addRunRows(t);
  addModelRows(t);
  addDrawRows(t);
  t.add(cli::outOption<SweepOptions>("Summary CSV to write, one row per run"));
  Option bounds;
  bounds.info.key = "bounds";
  bounds.info.metavar = "B1,B2,B3";
  bounds.info.domain = "> 0";
  bounds.apply = [](const cli::RawValue& r, SweepOptions& o) {
    const auto v = cli::parseList(r, 3, 3, Domain::positive());
    o.bounds_deg = {v[0], v[1], v[2]};
  };
  bounds.show_default = [](const SweepOptions& o) { return cli::jointText(o.bounds_deg); };
  t.add(std::move(bounds)
            .group(Group::output)
            .summary("Error bounds for the within_bounds column: max |error| over the run at MCP,PIP,DIP")
            .unit("deg")
            .note("the paper's, section 4"));
  t.add(cli::quietOption<SweepOptions>());
  addInterruptionRows(t);
  return t;
}

}  // namespace

namespace {

/// The flag a run-length refusal names: --dt when given, else --duration.
std::string lengthFlag(const RawValues& raw) {
  return raw.count("dt") ? "dt" : (raw.count("duration") ? "duration" : "dt");
}

[[noreturn]] void failFlag(const std::string& key, const std::string& problem) {
  cli::fail(cli::Source{"", 0, key}, problem);
}

/// Run length and total cost: an absurd size is refused with the estimate.
/// The ratio is checked in double first: a tiny dt overflows.
void checkSweepSize(const SweepOptions& out, const RawValues& raw) {
  const std::string len_flag = lengthFlag(raw);
  if (out.dt_s > out.duration_s) {
    failFlag(len_flag, cli::shortestNumber(out.dt_s) + " s is longer than the duration " +
                           cli::shortestNumber(out.duration_s) + " s");
  }
  const double per_run = std::ceil(out.duration_s / out.dt_s - 1e-9);
  if (!(per_run <= static_cast<double>(kMaxSamplesPerRun))) {
    std::ostringstream m;
    m.precision(3);
    m << "--duration " << cli::shortestNumber(out.duration_s) << " s at --dt "
      << cli::shortestNumber(out.dt_s) << " s is " << per_run << " samples per run; the limit is "
      << kMaxSamplesPerRun << " samples";
    failFlag(len_flag, m.str());
  }
  const double cost = sampleCost_s(out.integrator);
  const long runs_here = runsOfProcess(out.first_run, out.runs, out.shard).count;
  const double hours = static_cast<double>(runs_here) * (per_run + 1.0) * cost / out.threads / 3600.0;
  if (hours > kMaxEstimatedHours) {
    std::ostringstream m;
    m.precision(3);
    m << runs_here << " runs of " << per_run << " samples would take about " << hours << " h on "
      << out.threads << (out.threads == 1 ? " thread" : " threads") << " (at about " << cost * 1e6
      << " us per sample with " << cli::integratorName(out.integrator) << "); the limit is "
      << kMaxEstimatedHours
      << " h: split the sweep with --shard K/N (joined by finger_sweep merge); an interrupted sweep "
         "continues "
         "with --resume";
    failFlag(raw.count("runs") ? "runs" : len_flag, m.str());
  }
  if (out.first_run > std::numeric_limits<long>::max() - out.runs)
    failFlag("first-run", "too large for --runs");
}

}  // namespace

const cli::OptionTable<SweepOptions>& sweepOptionTable() {
  static const cli::OptionTable<SweepOptions> table = makeTable();
  return table;
}

const std::vector<cli::OptionInfo>& sweepOptionInfos() {
  static const std::vector<cli::OptionInfo> infos = sweepOptionTable().infos(SweepOptions{});
  return infos;
}

ParseOutcome parseCommandLine(int argc, const char* const* argv, SweepOptions& out) {
  const std::vector<cli::OptionInfo>& infos = sweepOptionInfos();
  cli::CommandLine line;
  if (cli::readCommandLine(program(), infos, argc, argv, line) == ParseOutcome::exit_success) {
    return ParseOutcome::exit_success;
  }
  const RawValues& raw = line.given;
  cli::refuseFaultConflict(raw);
  const unsigned hw = std::thread::hardware_concurrency();
  out.threads = hw == 0 ? 1 : static_cast<int>(std::min(hw, 1024u));
  sweepOptionTable().apply(raw, out);
  if (!out.fault_enabled) out.ranges.fault_mu_Nm = Range{0.0, 0.0};
  cli::checkApplies(infos, raw, cli::controllerName(out.controller), cli::integratorName(out.integrator));
  if (out.out_path == cli::AtomicOutput::kStandardOutput && (out.resume || out.shard.active())) {
    failFlag(out.resume ? "resume" : "shard", "needs a file for --out (standard output keeps no journal)");
  }
  checkSweepSize(out, raw);
  if (!out.reference_given) {
    out.reference_path = cli::defaultReferencePath();
    if (out.reference_path.empty()) {
      failFlag("reference",
               "no default reference data found (looked in <exe>/../share/fingersmc/ and the source tree's "
               "data/); give --reference PATH");
    }
  }
  return ParseOutcome::run;
}

double sampleCost_s(sim::Integrator integrator) {
  switch (integrator) {
    case sim::Integrator::cvode:
      return kSampleCostCvode_s;
    case sim::Integrator::erk:
      return kSampleCostErk_s;
    case sim::Integrator::etd:
      return kSampleCostEtd_s;
  }
  return kSampleCostCvode_s;
}

double effectiveRtol(const SweepOptions& o) {
  if (o.rtol) return *o.rtol;
  const bool adaptive_erk = o.integrator == sim::Integrator::erk && o.erk_fixed_steps == 0;
  const bool etd = o.integrator == sim::Integrator::etd;  // its adaptive loop after a fast segment
  return adaptive_erk || etd ? kSweepErkRtol : sim::PlantOptions{}.rtol;
}

}  // namespace finger_sweep
