// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_options.hpp"

#include "cli_text.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>
#include <vector>

#ifndef FINGERSMC_VERSION
#define FINGERSMC_VERSION "unknown"
#endif

namespace finger_sweep {
namespace {

namespace fs = std::filesystem;
namespace cli = fingersmc::cli;
namespace sim = fingersmc::sim;

struct Key {
  const char* name;
  const char* type_name;  // empty for a flag
  const char* help;
};

// Each help text gives the unit, the domain and the default (issue 5:
// --help documents every flag).
const Key kKeys[] = {
    {"runs", "N", "Number of runs, 1..10000000. Default: 100"},
    {"first-run", "K",
     "Index of the first run, >= 0: runs K..K+N-1 are drawn exactly as in a sweep from 0 (to redo "
     "one run, or to split a sweep over machines). Default: 0"},
    {"seed", "S", "Seed of the sweep, a whole number 0..2^64-1. Default: 1"},
    {"threads", "N",
     "Worker threads, 1..1024; the file does not depend on it. Default: the number of hardware "
     "threads"},
    {"out", "PATH", "Summary CSV to write, one row per run. Default: finger_sweep.csv"},
    {"reference", "PATH",
     "Reference CSV (t_s,mcp_deg,pip_deg,dip_deg), fitted by a sixth-order polynomial. Default: the "
     "shipped index_finger_closing.csv"},
    {"duration", "S", "Simulated time of each run [s], > 0. Default: 0.96 (spec 7)"},
    {"dt", "S", "Control sampling time [s], > 0, at most the duration. Default: 0.001 (spec 7)"},
    {"controller", "smc|smc-model|ctc|pid",
     "Controller in the loop (see finger_sim --help). Default: smc (the paper's)"},
    {"integrator", "cvode|erk",
     "Plant integrator: CVODE (the reference path) or ARKODE ERKStep Dormand-Prince (fast). Default: "
     "cvode"},
    {"rtol", "R", "Relative tolerance of the integrator, > 0. Default: the simulator's (1e-8)"},
    {"atol", "A", "Absolute tolerance of the integrator, > 0. Default: the simulator's (1e-9)"},
    {"erk-steps", "N",
     "erk only: N fixed, equal steps per sample instead of adaptive ones (no error control; on the "
     "paper scenario at 1 kHz, 7 stays within 7e-10 rad of a tight run at 0.56-0.68x the CPU of adaptive "
     "erk), 0..100000; 0: adaptive. Default: 0"},
    {"model-error", "F",
     "Each mass, inertia, length and viscous friction of the controller's model is the plant's "
     "times 1 + U(-F, F), independently per link (lengths move the centre of mass and the tendon "
     "attachment with them), 0 <= F < 1. Default: 0.2"},
    {"fault-mu", "NM|MIN,MAX",
     "PIP Coulomb friction of the fault [N m], >= 0, fixed or uniform in [MIN, MAX]. Default: 5e-4 "
     "(spec 7)"},
    {"fault-time", "S|MIN,MAX",
     "Time the fault switches on [s], >= 0, fixed or uniform. Default: 0.5 (paper section 4)"},
    {"no-fault", "", "Runs without the PIP fault (conflicts with --fault-mu and --fault-time)"},
    {"angle-noise", "STD|MIN,MAX",
     "Standard deviation of Gaussian noise on each measured angle [rad], >= 0, fixed or uniform per "
     "run. Default: 0"},
    {"rate-noise", "STD|MIN,MAX",
     "Standard deviation of Gaussian noise on each measured rate [rad/s], >= 0. Default: 0"},
    {"quantum", "Q|MIN,MAX",
     "Encoder resolution: measured angles rounded to multiples of Q [rad], >= 0 (0: none). Default: "
     "0"},
    {"delay-probability", "P", "Probability that a run has a one-sample measurement delay, 0..1. Default: 0"},
    {"force-limit", "F|MIN,MAX",
     "Upper limit of every tendon force [N], > 0, fixed or uniform per run; the plant is then driven "
     "by the allocated (limited) tendon forces. Default: no limit"},
    {"bounds", "B1,B2,B3",
     "Error bounds [deg] for the within_bounds column: max |error| over the run at MCP,PIP,DIP, > 0. "
     "Default: 0.1,0.8,0.8 (the paper's, section 4)"},
    {"quiet", "", "Print no summary (errors still go to stderr)"},
    // Interruption and batch schedulers (sweep_journal.hpp, sweep_shard.hpp).
    {"resume", "",
     "Continue an interrupted sweep from the journal next to --out (OUT.journal), given the same flags: "
     "journaled runs are kept, the others run, and the file is the one an uninterrupted sweep writes. No "
     "journal: the sweep starts from its first run; --out complete and no journal: nothing to do (exit 0)"},
    {"shard", "K/N",
     "Run slice K (0..N-1) of N of the sweep's runs, N <= --runs: contiguous runs, slice sizes within one "
     "of each other. The file starts with a '# finger_sweep-shard-1' line naming the sweep and the slice; "
     "'finger_sweep merge OUT SHARD...' joins the slices into the one-machine file. Default: the whole "
     "sweep"},
};

const char* kHelpFooter = R"(
OUTPUT
  One CSV row per run, in run order, written to a temporary file in the
  folder of --out and renamed when the sweep ends: a failed sweep leaves no
  partial file and keeps an earlier one. The same --seed and flags give the
  same file byte for byte, whatever --threads. Columns: run, run_seed,
  controller, then the drawn values (mass_scale_1..3, inertia_scale_1..3,
  length_scale_1..3, viscous_scale_1..3, fault_mu_Nm, fault_time_s,
  angle_noise_std_rad, rate_noise_std_rad_s, angle_quantum_rad, delay,
  force_limit_N), then status (ok, or the integrator's failure flag),
  max_error_deg_1..3, rms_error_deg_1..3, max_error_after_fault_deg_1..3,
  peak_flexor_N_1..3, peak_extensor_N_1..3, within_bounds (1: every joint's
  max error within --bounds), controller_faults, clipped_samples and the
  solver statistics steps, rhs_evals, error_test_failures, root_events,
  stick_events, slip_events, max_steps_in_sample. Index 1 is MCP, 2 PIP,
  3 DIP. Errors e = theta_ref - theta of the true plant state, every row.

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
  the --shard files of one sweep, checking that they tile it.

EXIT STATUS
  0 success (runs whose integrator failed are rows with their status), 2 bad
  input (one line on stderr naming the flag or file), 1 writing failed, 130
  or 143 stopped by SIGINT or SIGTERM (the journal kept).
)";

[[noreturn]] void fail(const std::string& flag, const std::string& problem) {
  throw UsageError("--" + flag + ": " + problem);
}

/// A finite double, all of the text (std::from_chars: no "0x", no units).
double parseNumber(const std::string& flag, const std::string& text) {
  const std::string t = cli::trimmed(text);
  if (t.empty()) fail(flag, "expected a number (got an empty value)");
  const char* b = t.data();
  if (*b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) fail(flag, "number out of range (got " + cli::quoted(t) + ")");
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    fail(flag, "expected a number (got " + cli::quoted(t) + ")");
  if (!std::isfinite(v)) fail(flag, "must be a finite number (got " + cli::quoted(t) + ")");
  return v + 0.0;  // -0 becomes +0
}

/// A whole number in [lo, hi].
template <class Int>
Int parseWhole(const std::string& flag, const std::string& text, Int lo, Int hi) {
  const std::string t = cli::trimmed(text);
  Int v = 0;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || r.ec == std::errc::invalid_argument || r.ptr != t.data() + t.size()) {
    fail(flag, "expected a whole number (got " + cli::quoted(t) + ")");
  }
  if (r.ec == std::errc::result_out_of_range || v < lo || v > hi) {
    fail(flag, "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " +
                   cli::quoted(t) + ")");
  }
  return v;
}

std::vector<std::string> splitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  for (char c : text) {
    if (c == ',') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

enum class Domain { non_negative, positive };

void checkDomain(const std::string& flag, double v, Domain d, const std::string& what) {
  if (d == Domain::positive && !(v > 0.0))
    fail(flag, what + "must be positive (got " + cli::shortestNumber(v) + ")");
  if (d == Domain::non_negative && v < 0.0)
    fail(flag, what + "must not be negative (got " + cli::shortestNumber(v) + ")");
}

/// "V" (a fixed value) or "MIN,MAX" (uniform), each in the domain.
Range parseRange(const std::string& flag, const std::string& text, Domain d) {
  const auto parts = splitCommas(text);
  if (parts.size() != 1 && parts.size() != 2) {
    fail(flag, "expected a value or MIN,MAX (got " + std::to_string(parts.size()) + " values in " +
                   cli::quoted(text) + ")");
  }
  Range r;
  r.min = parseNumber(flag, parts[0]);
  r.max = parts.size() == 2 ? parseNumber(flag, parts[1]) : r.min;
  checkDomain(flag, r.min, d, parts.size() == 2 ? "MIN " : "");
  checkDomain(flag, r.max, d, "MAX ");
  if (r.min > r.max)
    fail(flag, "MIN " + cli::shortestNumber(r.min) + " is above MAX " + cli::shortestNumber(r.max));
  return r;
}

template <class Enum, std::size_t N>
Enum parseChoice(const std::string& flag, const std::string& text,
                 const std::pair<const char*, Enum> (&choices)[N]) {
  const std::string t = cli::trimmed(text);
  std::string names;
  for (const auto& c : choices) {
    if (t == c.first) return c.second;
    names += names.empty() ? "" : ", ";
    names += c.first;
  }
  fail(flag, "expected one of " + names + " (got " + cli::quoted(t) + ")");
}

/// --shard K/N against --runs (every slice must hold a run).
Shard parseShard(const std::string& text, long runs) {
  const std::string t = cli::trimmed(text);
  const std::size_t slash = t.find('/');
  if (slash == std::string::npos) fail("shard", "expected K/N, e.g. 0/4 (got " + cli::quoted(t) + ")");
  Shard s;
  s.count = parseWhole<long>("shard", t.substr(slash + 1), 1, kMaxRuns);
  s.index = parseWhole<long>("shard", t.substr(0, slash), 0, s.count - 1);
  if (s.count > runs) {
    fail("shard", std::to_string(s.count) + " slices of " + std::to_string(runs) +
                      (runs == 1 ? " run" : " runs") + " leave some empty (N must be at most --runs)");
  }
  return s;
}

fs::path executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

std::string defaultReferencePath() {
  std::error_code ec;
  const fs::path dir = executableDir();
  if (!dir.empty()) {
    const fs::path installed = dir / ".." / "share" / "fingersmc" / "index_finger_closing.csv";
    if (fs::is_regular_file(installed, ec)) return installed.lexically_normal().string();
  }
#ifdef FINGERSMC_SOURCE_DATA_DIR
  const fs::path source = fs::path(FINGERSMC_SOURCE_DATA_DIR) / "index_finger_closing.csv";
  if (fs::is_regular_file(source, ec)) return source.string();
#endif
  return "";
}

const char* integratorName(sim::Integrator i) noexcept {
  return i == sim::Integrator::cvode ? "cvode" : "erk";
}

ParseOutcome parseCommandLine(int argc, const char* const* argv, SweepOptions& out) {
  CLI::App app{"finger_sweep " FINGERSMC_VERSION
               ": Monte Carlo robustness sweep of the finger_sim scenario (issue 5). Runs N closed-loop "
               "scenarios with the controller's model, the fault, the sensor and the tendon limits drawn "
               "from the given ranges by a seed, and writes one CSV summary row per run.",
               "finger_sweep"};
  app.set_version_flag("--version", "finger_sweep " FINGERSMC_VERSION);
  app.footer(kHelpFooter);
  app.get_formatter()->column_width(34);

  // Every key is read as text and converted below, so that each bad value
  // gets our message; a repeated flag is found by its count.
  std::map<std::string, std::vector<std::string>> values;
  std::map<std::string, CLI::Option*> options;
  for (const Key& k : kKeys) {
    const std::string flag = std::string("--") + k.name;
    CLI::Option* o = nullptr;
    if (k.type_name[0] == '\0') {
      o = app.add_flag(flag, k.help)->disable_flag_override();
    } else {
      o = app.add_option(flag, values[k.name], k.help)
              ->type_name(k.type_name)
              ->expected(1)
              ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
              ->allow_extra_args(false);
    }
    options[k.name] = o;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return ParseOutcome::exit_success;
  } catch (const CLI::CallForVersion&) {
    std::cout << "finger_sweep " FINGERSMC_VERSION "\n";
    return ParseOutcome::exit_success;
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    throw UsageError(msg + " (see --help)");
  }
  for (const Key& k : kKeys) {
    if (options[k.name]->count() > 1) fail(k.name, "given more than once");
  }
  auto get = [&](const char* key) -> const std::string* {
    const auto it = values.find(key);
    if (it == values.end() || it->second.empty()) return nullptr;
    return &it->second.front();
  };
  auto given = [&](const char* key) { return options[key]->count() > 0; };

  if (const auto* v = get("runs")) out.runs = parseWhole<long>("runs", *v, 1, kMaxRuns);
  if (const auto* v = get("first-run"))
    out.first_run = parseWhole<long>("first-run", *v, 0, 1'000'000'000'000L);
  if (const auto* v = get("seed")) {
    out.seed = parseWhole<std::uint64_t>("seed", *v, 0, std::numeric_limits<std::uint64_t>::max());
  }
  const unsigned hw = std::thread::hardware_concurrency();
  out.threads = hw == 0 ? 1 : static_cast<int>(std::min(hw, 1024u));
  if (const auto* v = get("threads")) out.threads = parseWhole<int>("threads", *v, 1, 1024);
  if (const auto* v = get("out")) {
    if (cli::trimmed(*v).empty()) fail("out", "expected a file name (got an empty value)");
    out.out_path = *v;
  }
  if (const auto* v = get("reference")) {
    if (cli::trimmed(*v).empty()) fail("reference", "expected a file name (got an empty value)");
    out.reference_path = *v;
  }
  if (const auto* v = get("duration")) {
    out.duration_s = parseNumber("duration", *v);
    checkDomain("duration", out.duration_s, Domain::positive, "");
  }
  if (const auto* v = get("dt")) {
    out.dt_s = parseNumber("dt", *v);
    checkDomain("dt", out.dt_s, Domain::positive, "");
  }
  if (const auto* v = get("controller")) {
    const std::string t = cli::trimmed(*v);
    const auto named = sim::controllerOptionsNamed(t);
    if (!named) {
      std::string names;
      for (const std::string& n : sim::controllerNames()) names += (names.empty() ? "" : ", ") + n;
      fail("controller", "expected one of " + names + " (got " + cli::quoted(t) + ")");
    }
    out.controller = *named;
  }
  if (const auto* v = get("integrator")) {
    static const std::pair<const char*, sim::Integrator> c[] = {{"cvode", sim::Integrator::cvode},
                                                                {"erk", sim::Integrator::erk}};
    out.integrator = parseChoice("integrator", *v, c);
  }
  if (const auto* v = get("rtol")) {
    out.rtol = parseNumber("rtol", *v);
    checkDomain("rtol", *out.rtol, Domain::positive, "");
  }
  if (const auto* v = get("atol")) {
    out.atol = parseNumber("atol", *v);
    checkDomain("atol", *out.atol, Domain::positive, "");
  }
  if (const auto* v = get("erk-steps")) {
    out.erk_fixed_steps = parseWhole<int>("erk-steps", *v, 0, sim::kMaxErkFixedStepsPerSample);
    if (out.integrator != sim::Integrator::erk) {
      fail("erk-steps", std::string("does not apply to --integrator ") + integratorName(out.integrator) +
                            " (only to erk)");
    }
  }
  DrawRanges& r = out.ranges;
  if (const auto* v = get("model-error")) {
    r.model_error_fraction = parseNumber("model-error", *v);
    if (r.model_error_fraction < 0.0 || !(r.model_error_fraction < 1.0)) {
      fail("model-error",
           "must be at least 0 and below 1 (got " + cli::shortestNumber(r.model_error_fraction) + ")");
    }
  }
  if (given("no-fault")) {
    for (const char* other : {"fault-mu", "fault-time"}) {
      if (given(other)) fail("no-fault", std::string("conflicts with --") + other + " (give one of them)");
    }
    out.fault_enabled = false;
  }
  if (const auto* v = get("fault-mu")) r.fault_mu_Nm = parseRange("fault-mu", *v, Domain::non_negative);
  if (const auto* v = get("fault-time")) r.fault_time_s = parseRange("fault-time", *v, Domain::non_negative);
  if (!out.fault_enabled) r.fault_mu_Nm = Range{0.0, 0.0};
  if (const auto* v = get("angle-noise"))
    r.angle_noise_std_rad = parseRange("angle-noise", *v, Domain::non_negative);
  if (const auto* v = get("rate-noise"))
    r.rate_noise_std_rad_s = parseRange("rate-noise", *v, Domain::non_negative);
  if (const auto* v = get("quantum")) r.angle_quantum_rad = parseRange("quantum", *v, Domain::non_negative);
  if (const auto* v = get("delay-probability")) {
    r.delay_probability = parseNumber("delay-probability", *v);
    if (r.delay_probability < 0.0 || r.delay_probability > 1.0) {
      fail("delay-probability",
           "must be between 0 and 1 (got " + cli::shortestNumber(r.delay_probability) + ")");
    }
  }
  if (const auto* v = get("force-limit")) {
    r.force_limit_N = parseRange("force-limit", *v, Domain::positive);
    r.force_limited = true;
  }
  if (const auto* v = get("bounds")) {
    const auto parts = splitCommas(*v);
    if (parts.size() != 3) {
      fail("bounds", "expected 3 comma-separated numbers (got " + std::to_string(parts.size()) + " in " +
                         cli::quoted(*v) + ")");
    }
    for (int i = 0; i < 3; ++i) {
      out.bounds_deg(i) = parseNumber("bounds", parts[static_cast<std::size_t>(i)]);
      checkDomain("bounds", out.bounds_deg(i), Domain::positive, "value " + std::to_string(i + 1) + " ");
    }
  }
  out.quiet = given("quiet");
  out.resume = given("resume");
  if (const auto* v = get("shard")) out.shard = parseShard(*v, out.runs);

  // Run length and total cost (issue 5: refuse an absurd size with the
  // estimate). The ratio is checked in double first: a tiny dt overflows.
  const std::string len_flag = given("dt") ? "dt" : (given("duration") ? "duration" : "dt");
  if (out.dt_s > out.duration_s) {
    fail(len_flag, cli::shortestNumber(out.dt_s) + " s is longer than the duration " +
                       cli::shortestNumber(out.duration_s) + " s");
  }
  const double per_run = std::ceil(out.duration_s / out.dt_s - 1e-9);
  if (!(per_run <= static_cast<double>(kMaxSamplesPerRun))) {
    std::ostringstream m;
    m.precision(3);
    m << "--duration " << cli::shortestNumber(out.duration_s) << " s at --dt "
      << cli::shortestNumber(out.dt_s) << " s is " << per_run << " samples per run; the limit is "
      << kMaxSamplesPerRun << " samples";
    fail(len_flag, m.str());
  }
  const double cost = out.integrator == sim::Integrator::erk ? kSampleCostErk_s : kSampleCostCvode_s;
  const long runs_here = runsOfProcess(out.first_run, out.runs, out.shard).count;
  const double hours = static_cast<double>(runs_here) * (per_run + 1.0) * cost / out.threads / 3600.0;
  if (hours > kMaxEstimatedHours) {
    std::ostringstream m;
    m.precision(3);
    m << runs_here << " runs of " << per_run << " samples would take about " << hours << " h on "
      << out.threads << (out.threads == 1 ? " thread" : " threads") << " (at about " << cost * 1e6
      << " us per sample with " << integratorName(out.integrator) << "); the limit is " << kMaxEstimatedHours
      << " h: split the sweep with --shard K/N (joined by finger_sweep merge); an interrupted "
         "sweep continues with --resume";
    fail(given("runs") ? "runs" : len_flag, m.str());
  }
  if (out.first_run > std::numeric_limits<long>::max() - out.runs) fail("first-run", "too large for --runs");

  if (out.reference_path.empty()) {
    out.reference_path = defaultReferencePath();
    if (out.reference_path.empty()) {
      fail("reference",
           "no default reference data found (looked in <exe>/../share/fingersmc/ and the source tree's "
           "data/); "
           "give --reference PATH");
    }
  }
  return ParseOutcome::run;
}

}  // namespace finger_sweep
