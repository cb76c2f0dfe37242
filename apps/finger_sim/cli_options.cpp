// SPDX-License-Identifier: BSD-3-Clause
#include "cli_options.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "cli_text.hpp"
#include "shipped_data.hpp"

#ifndef FINGERSMC_VERSION
#define FINGERSMC_VERSION "unknown"
#endif

namespace finger_sim {
namespace {

namespace cli = fingersmc::cli;
using cli::RawValue;
using cli::RawValues;
using cli::Source;

const char* kHelpFooter = R"(
DEFAULT REFERENCE
  Without --reference, finger_sim uses index_finger_closing.csv from
  <prefix>/share/fingersmc/ next to an installed executable (<prefix>/bin),
  else from the source tree's data/ folder it was built from.

CONFIG FILE (--config FILE)
  The same keys as the long flags, without '--', one per line:
      # paper scenario with a stronger fault
      fault-mu = 2e-3
      lambda = [50, 50, 50]      # or "50,50,50" or 50
      reference = "my_data.csv"  # relative paths: to the config file's folder
      no-fault = false           # flags take true or false
  '#' starts a comment; '_' may stand for '-' in a key (fault_mu). An
  unknown key, a key given twice and sections ([...]) are errors. A flag
  given on the command line overrides the same key in the file.

TRACE
  The trace (--out) is written to a temporary file in the same folder and
  renamed when the run succeeds: a failed run leaves no partial file and
  keeps an earlier one. With --out - it goes to standard output as it is
  computed (for a pipe), and the summary to stderr. Columns: t,
  theta_ref_1..3, theta_1..3, omega_1..3, sigma_1..3, u_1..3,
  u_eq_hat_1..3, F_flex_1..3, F_ext_1..3, tip_x, tip_y, tau_fault_2 (SI: s,
  rad, rad/s, N m, N, m); row k holds the state at t_k = k dt and the
  control applied on [t_k, t_k+1). Index 1 is MCP, 2 PIP, 3 DIP.

EXIT STATUS
  0 success, 2 bad input (one line on stderr naming the flag, file, line or
  field), 1 the simulation or writing the trace failed.
)";

const cli::ProgramText& program() {
  static const cli::ProgramText text{
      "finger_sim", FINGERSMC_VERSION,
      "simulate the sliding-mode control of a tendon-driven prosthetic finger (Yagiz, Arslan, Hacioglu "
      "2007) and write a CSV trace. With no arguments it runs the paper scenario (spec 7).",
      kHelpFooter, true};
  return text;
}

/// The command line, then the file for keys not given there; a fault
/// setting on the command line beats the opposite one in the file
/// (--fault-mu undoes the file's no-fault, --no-fault its fault-mu).
RawValues merged(const cli::CommandLine& line) {
  cli::refuseFaultConflict(line.given);
  cli::refuseFaultConflict(line.from_file);
  RawValues raw = line.given;
  const bool cli_fault_on = raw.count("fault-mu") || raw.count("fault-time");
  for (const auto& [key, value] : line.from_file) {
    if (key == "no-fault" && cli_fault_on) continue;
    if ((key == "fault-mu" || key == "fault-time") && raw.count("no-fault")) continue;
    raw.emplace(key, value);
  }
  return raw;
}

/// dt at most the duration, at most kMaxSamples intervals (the ratio is
/// checked in double first: a tiny dt overflows a long).
void checkRunLength(const CliOptions& out, const RawValues& raw) {
  const auto dt = raw.find("dt");
  const auto duration = raw.find("duration");
  const Source src = dt != raw.end()
                         ? dt->second.source
                         : (duration != raw.end() ? duration->second.source : Source{"", 0, "dt"});
  if (out.dt_s > out.duration_s) {
    cli::fail(src, cli::shortestNumber(out.dt_s) + " s is longer than the duration " +
                       cli::shortestNumber(out.duration_s) + " s");
  }
  const double ratio = out.duration_s / out.dt_s;
  if (ratio <= static_cast<double>(kMaxSamples)) return;
  // The estimate: about 600 bytes per trace row and at most about 40 us of
  // CVODE per sample (the measured costs are in docs/performance.md).
  std::ostringstream msg;
  msg.precision(3);
  msg << cli::shortestNumber(out.duration_s) << " s at a step of " << cli::shortestNumber(out.dt_s)
      << " s is ";
  // The factors are below 1, so only an infinite ratio (a denormal dt)
  // overflows; it is then bounded by the largest double.
  const bool finite = std::isfinite(ratio);
  const double n = finite ? ratio : std::numeric_limits<double>::max();
  const char* about = finite ? "about " : "more than ";
  msg << about << n << " samples (a trace of " << about << n * 6e-7 << " GB and " << about
      << n * (40e-6 / 3600.0) << " h of simulation)";
  msg << "; the limit is " << kMaxSamples << " samples";
  cli::fail(src, msg.str());
}

/// Where a key was given (command line or config file), or its flag.
Source sourceOf(const RawValues& raw, const char* key) {
  const auto it = raw.find(key);
  return it != raw.end() ? it->second.source : Source{"", 0, key};
}

/// The combinations --pil refuses: the firmware runs the paper's SMC in
/// float, so another controller or --scalar double cannot run on it; the
/// link options apply only to the target they belong to.
void checkPil(CliOptions& out, const RawValues& raw) {
  const bool qemu = out.pil == PilTarget::qemu;
  const bool serial = out.pil == PilTarget::serial;
  const struct {
    const char* key;
    bool applies;
    const char* needs;
  } link_keys[] = {{"pil-image", qemu, "--pil qemu"},
                   {"baud", serial, "--pil serial:PATH"},
                   {"pil-timeout", qemu || serial, "--pil"},
                   {"pil-clock-hz", qemu || serial, "--pil"}};
  for (const auto& k : link_keys) {
    if (raw.count(k.key) && !k.applies)
      cli::fail(sourceOf(raw, k.key), std::string("applies only with ") + k.needs);
  }
  if (out.pil == PilTarget::none) return;
  const std::string controller = cli::controllerName(out.controller);
  if (controller != "smc") {
    cli::fail(sourceOf(raw, "pil"),
              "the firmware runs the paper's SMC (--controller smc) only, not --controller " + controller);
  }
  if (raw.count("scalar") && out.controller_scalar != fingersmc::sim::ControllerScalar::float32) {
    cli::fail(sourceOf(raw, "scalar"), "the firmware computes in float: --pil runs with --scalar float");
  }
  out.controller_scalar = fingersmc::sim::ControllerScalar::float32;
}

}  // namespace

ParseOutcome parseCommandLine(int argc, const char* const* argv, CliOptions& out) {
  const std::vector<cli::OptionInfo>& infos = simOptionInfos();
  cli::CommandLine line;
  if (cli::readCommandLine(program(), infos, argc, argv, line) == ParseOutcome::exit_success) {
    return ParseOutcome::exit_success;
  }
  out.config_path = line.config_path;
  const RawValues raw = merged(line);
  simOptionTable().apply(raw, out);
  if (!out.fault_enabled) out.fault_mu_Nm = 0.0;
  // A gain the chosen controller does not have is an error, not silently
  // ignored: --gamma with --controller pid would change nothing.
  cli::checkApplies(infos, raw, cli::controllerName(out.controller), cli::integratorName(out.integrator));
  checkRunLength(out, raw);
  checkPil(out, raw);
  if (!out.reference_given) {
    out.reference_path = cli::defaultReferencePath();
    if (out.reference_path.empty()) {
      cli::fail(Source{"", 0, "reference"},
                "no default reference data found (looked in <exe>/../share/fingersmc/ and the source tree's "
                "data/); give --reference PATH");
    }
  }
  return ParseOutcome::run;
}

}  // namespace finger_sim
