// SPDX-License-Identifier: BSD-3-Clause
#include "cli_options.hpp"

#include "cli_text.hpp"

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/sim/plant.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <limits>
#include <map>
#include <sstream>

#ifndef FINGERSMC_VERSION
#define FINGERSMC_VERSION "unknown"
#endif

namespace finger_sim {
namespace {

namespace fs = std::filesystem;
namespace cli = fingersmc::cli;

/// One key of the command line and the config file (same names, without
/// the leading "--" in the file).
struct Key {
  const char* name;
  const char* type_name;  // empty for a flag
  const char* help;
};

// The help text of each key says its unit, its default and where that comes
// from, so that --help documents every flag (issue 4).
const Key kKeys[] = {
    {"reference", "PATH",
     "Reference CSV (t_s,mcp_deg,pip_deg,dip_deg; data/README.md). Default: the shipped "
     "index_finger_closing.csv (see DEFAULT REFERENCE below)"},
    {"out", "PATH", "Trace CSV to write, one row per control sample. Default: finger_sim.csv"},
    {"duration", "S", "Simulated time [s], > 0. Default: 0.96 (the last data sample, spec 7)"},
    {"dt", "S", "Control sampling time [s], > 0. Default: 0.001 (1 kHz, spec 7)"},
    {"lambda", "L|L1,L2,L3",
     "Sliding-surface slopes Lambda [1/s], > 0, one for all joints or MCP,PIP,DIP. Default: 50 "
     "(spec 7)"},
    {"gamma", "G|G1,G2,G3", "Reaching gains Gamma [1/s], > 0. Default: 200,400,600 (paper Table 2)"},
    {"filter-tau", "S",
     "Time constant T of the equivalent-control filter [s], >= 0 (0: no filtering). Default: "
     "0.001 (paper Table 2)"},
    {"fault-mu", "NM",
     "Coulomb friction of the PIP fault [N m], >= 0 (paper eq. 17). Default: 5e-4 (spec 7)"},
    {"fault-time", "S", "Time the PIP fault switches on [s], >= 0. Default: 0.5 (paper section 4)"},
    {"no-fault", "", "Run without the PIP fault (same as --fault-mu 0)"},
    {"friction", "exact|tanh",
     "Fault friction model: exact stick-slip (spec 3) or a regularized tanh. Default: exact"},
    {"init-ueq", "gravity|zero",
     "Start of the filter state u_eq_hat and u_-1: G(theta(0)) of the controller's model, or 0. "
     "Default: gravity (spec 7)"},
    {"model-scale", "K",
     "The controller's model masses and inertias times K, > 0 (the plant keeps Table 1). "
     "Default: 1"},
    {"gravity", "GX,GY",
     "Gravity in the base frame [m/s^2] (x along the metacarpal, y to the palm side), for plant "
     "and controller. Default: 0,-9.81 (spec 2)"},
    {"controller", "smc|smc-model|ctc|pid",
     "smc: the paper's SMC (spec 5); smc-model: SMC with the computed equivalent control (paper "
     "eqs. 12-14); ctc: computed-torque PD; pid: independent-joint PID with gravity feed-forward. "
     "Default: smc"},
    // The baselines' gains; their defaults are appended from each
    // controller's Options (libraryDefault below), never repeated here.
    {"boundary-layer", "PHI|P1,P2,P3",
     "smc-model only: boundary-layer widths Phi on sigma [rad/s], > 0 (paper eq. 14). Default: "},
    {"ctc-kp", "KP|KP1,KP2,KP3", "ctc only: stiffness Kp of the error dynamics [1/s^2], > 0. Default: "},
    {"ctc-kd", "KD|KD1,KD2,KD3", "ctc only: damping Kd of the error dynamics [1/s], > 0. Default: "},
    {"pid-kp", "KP|KP1,KP2,KP3", "pid only: proportional gains Kp [N m/rad], >= 0. Default: "},
    {"pid-ki", "KI|KI1,KI2,KI3", "pid only: integral gains Ki [N m/(rad s)], >= 0. Default: "},
    {"pid-kd", "KD|KD1,KD2,KD3",
     "pid only: derivative gains Kd on the error rate [N m s/rad], >= 0. Default: "},
    {"pid-integral-limit", "I|I1,I2,I3",
     "pid only: bound on the integral torque |I_k| (anti-windup clamp) [N m], >= 0. Default: "},
    {"pid-no-gravity-ff", "", "pid only: no gravity feed-forward G(theta) of the controller's model"},
    {"integrator", "cvode|erk",
     "Plant integrator: CVODE (the reference path) or ARKODE ERKStep Dormand-Prince (fast). "
     "Default: cvode"},
    {"rtol", "R", "Relative tolerance of the integrator, in [1e-15, 1). Default: "},
    {"erk-steps", "N",
     "erk only: N fixed, equal steps per sample instead of adaptive ones (no error control: rtol and "
     "atol are not used; on the paper scenario at 1 kHz, 7 stays within 7e-10 rad of a tight run at "
     "0.56-0.68x the CPU of adaptive erk), 0..100000; 0: adaptive. Default: 0"},
    {"atol", "A", "Absolute tolerance of the integrator [rad, rad/s], > 0. Default: "},
    {"fit-order", "N",
     "Order of the least-squares polynomial fitted to each joint, 0..10. Default: 6 (paper "
     "section 4)"},
    {"quiet", "", "Print no summary (errors still go to stderr)"},
};

constexpr int kFitMaxOrder = 10;  // PolynomialReference<double>::kMaxOrder

/// Where a raw value came from, for the error message.
struct Source {
  std::string file;  // empty: the command line
  int line = 0;
  std::string key;

  std::string where() const {
    if (file.empty()) return "--" + key;
    return file + ":" + std::to_string(line) + ": field '" + key + "'";
  }
};

struct RawValue {
  std::string text;
  Source source;
};

[[noreturn]] void fail(const Source& s, const std::string& problem) {
  throw UsageError(s.where() + ": " + problem);
}

/// A finite double, all of the text, nothing else (std::from_chars, so
/// "0x10", "1e", "1.5s" and "" are all refused).
double parseNumber(const std::string& text, const Source& s) {
  std::string t = cli::trimmed(text);
  if (t.empty()) fail(s, "expected a number (got an empty value)");
  const char* b = t.data();
  if (*b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) fail(s, "number out of range (got " + cli::quoted(t) + ")");
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    fail(s, "expected a number (got " + cli::quoted(t) + ")");
  if (!std::isfinite(v)) fail(s, "must be a finite number (got " + cli::quoted(t) + ")");
  return v;
}

double parsePositive(const RawValue& r) {
  const double v = parseNumber(r.text, r.source);
  if (!(v > 0.0)) fail(r.source, "must be positive (got " + cli::trimmed(r.text) + ")");
  return v;
}

double parseNonNegative(const RawValue& r) {
  const double v = parseNumber(r.text, r.source);
  if (v < 0.0) fail(r.source, "must not be negative (got " + cli::trimmed(r.text) + ")");
  return v + 0.0;  // -0 becomes +0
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

/// What each number of a list must be.
enum class Bound { any, positive, non_negative };

/// n_a or n_b comma-separated numbers, each within its bound.
std::vector<double> parseList(const RawValue& r, std::size_t n_a, std::size_t n_b, Bound bound) {
  const auto parts = splitCommas(r.text);
  if (parts.size() != n_a && parts.size() != n_b) {
    std::string want = std::to_string(n_a);
    if (n_b != n_a) want += " or " + std::to_string(n_b);
    fail(r.source, "expected " + want + " comma-separated numbers (got " + std::to_string(parts.size()) +
                       " in " + cli::quoted(r.text) + ")");
  }
  std::vector<double> v;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    Source s = r.source;
    const double x = parseNumber(parts[i], s);
    if (bound == Bound::positive && !(x > 0.0)) {
      fail(s, "value " + std::to_string(i + 1) + " must be positive (got " + cli::trimmed(parts[i]) + ")");
    }
    if (bound == Bound::non_negative && x < 0.0) {
      fail(s,
           "value " + std::to_string(i + 1) + " must not be negative (got " + cli::trimmed(parts[i]) + ")");
    }
    v.push_back(x + 0.0);
  }
  return v;
}

/// One value for all joints or MCP,PIP,DIP.
fingersmc::JointVector<double> parseJointList(const RawValue& r, Bound bound = Bound::positive) {
  const auto v = parseList(r, 1, 3, bound);
  if (v.size() == 1) return fingersmc::JointVector<double>::Constant(v[0]);
  return {v[0], v[1], v[2]};
}

template <class Enum, std::size_t N>
Enum parseChoice(const RawValue& r, const std::pair<const char*, Enum> (&choices)[N]) {
  const std::string t = cli::trimmed(r.text);
  std::string names;
  for (const auto& c : choices) {
    if (t == c.first) return c.second;
    names += names.empty() ? "" : ", ";
    names += c.first;
  }
  fail(r.source, "expected one of " + names + " (got " + cli::quoted(t) + ")");
}

bool parseBool(const RawValue& r) {
  const std::string t = cli::trimmed(r.text);
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  fail(r.source, "expected true or false (got " + cli::quoted(t) + ")");
}

/// A whole number in [lo, hi].
int parseWholeNumber(const RawValue& r, int lo, int hi) {
  const std::string t = cli::trimmed(r.text);
  int v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || res.ec != std::errc() || res.ptr != t.data() + t.size()) {
    fail(r.source, "expected a whole number (got " + cli::quoted(t) + ")");
  }
  if (v < lo || v > hi) {
    fail(r.source,
         "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " + t + ")");
  }
  return v;
}

const Key* findKey(const std::string& name) {
  for (const Key& k : kKeys) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

/// Reads the config file: `key = value` lines (a TOML subset, see --help).
std::map<std::string, RawValue> readConfigFile(const std::string& path) {
  const Source flag{"", 0, "config"};
  std::error_code ec;
  if (fs::is_directory(path, ec)) fail(flag, ("'" + path + "'") + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(flag, "cannot read " + ("'" + path + "'") + ": " + std::strerror(errno));
  // A config file is a few hundred bytes; a huge one is a mistake (the
  // wrong file), refused before it is read into memory.
  constexpr std::uintmax_t kMaxBytes = 1u << 20;
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxBytes) {
    fail(flag, ("'" + path + "'") + " is " + std::to_string(size) + " bytes; a config file is at most 1 MiB");
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  if (text.size() >= 3 && text.compare(0, 3, "\xEF\xBB\xBF") == 0) text.erase(0, 3);

  const fs::path base = fs::path(path).parent_path();
  std::map<std::string, RawValue> values;
  std::istringstream lines(text);
  std::string line;
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    Source here{path, number, ""};
    auto locate = [&](const std::string& problem) -> UsageError {
      return UsageError(path + ":" + std::to_string(number) + ": " + problem);
    };
    if (line.find('\0') != std::string::npos)
      throw locate("binary data (a NUL byte); expected 'key = value'");
    std::string t = cli::trimmed(line);
    if (t.empty() || t[0] == '#') continue;
    if (t[0] == '[') throw locate("sections are not supported; put every key at the top level");
    const auto eq = t.find('=');
    if (eq == std::string::npos) throw locate("expected 'key = value' (got " + cli::quoted(t) + ")");
    std::string key = cli::trimmed(t.substr(0, eq));
    std::string value = cli::trimmed(t.substr(eq + 1));
    for (char& c : key) {
      if (c == '_') c = '-';  // TOML habit: fault_mu means fault-mu
    }
    here.key = key;
    if (key.empty()) throw locate("missing key before '='");
    if (key == "config") fail(here, "a config file cannot include another one");
    const Key* k = findKey(key);
    if (k == nullptr) fail(here, "unknown key (the keys are the long flags without '--'; see --help)");
    // Value forms: "quoted string" (no escapes), [a, b, c] array, or bare;
    // a bare or array value may end in a # comment.
    if (!value.empty() && value[0] == '"') {
      const auto close = value.find('"', 1);
      if (close == std::string::npos) fail(here, "missing closing '\"'");
      const std::string rest = cli::trimmed(value.substr(close + 1));
      if (!rest.empty() && rest[0] != '#') fail(here, "unexpected text after the closing '\"'");
      value = value.substr(1, close - 1);
    } else {
      const auto hash = value.find('#');
      if (hash != std::string::npos) value = cli::trimmed(value.substr(0, hash));
      if (!value.empty() && value[0] == '[') {
        if (value.back() != ']') fail(here, "missing closing ']'");
        value = value.substr(1, value.size() - 2);
      }
    }
    if (value.empty()) fail(here, "missing value after '='");
    if ((key == "reference" || key == "out") && fs::path(value).is_relative()) {
      value = (base / value).lexically_normal().string();  // relative to the config file
    }
    const auto prev = values.find(key);
    if (prev != values.end()) {
      fail(here, "given twice (first on line " + std::to_string(prev->second.source.line) + ")");
    }
    values[key] = RawValue{value, here};
  }
  return values;
}

std::string jointText(const fingersmc::JointVector<double>& v) {
  return cli::shortestNumber(v(0)) + "," + cli::shortestNumber(v(1)) + "," + cli::shortestNumber(v(2));
}

/// The default a key's help text ends with when it is the library's own
/// (the simulator's tolerances, the baselines' gains), named with its source.
std::string libraryDefault(const std::string& key) {
  const fingersmc::sim::PlantOptions plant{};
  const fingersmc::ModelSlidingModeController<double>::Options smc_model{};
  const fingersmc::ComputedTorqueController<double>::Options ctc{};
  const fingersmc::PidController<double>::Options pid{};
  if (key == "rtol") return cli::shortestNumber(plant.rtol) + " (sim::PlantOptions)";
  if (key == "atol") return cli::shortestNumber(plant.atol) + " (sim::PlantOptions)";
  if (key == "boundary-layer") return jointText(smc_model.boundary_layer_rad_s) + " (model_sliding_mode.hpp)";
  if (key == "ctc-kp") return jointText(ctc.kp_per_s2) + " (computed_torque.hpp)";
  if (key == "ctc-kd") return jointText(ctc.kd_per_s) + " (computed_torque.hpp)";
  if (key == "pid-kp") return jointText(pid.kp_Nm_per_rad) + " (pid.hpp)";
  if (key == "pid-ki") return jointText(pid.ki_Nm_per_rad_s) + " (pid.hpp)";
  if (key == "pid-kd") return jointText(pid.kd_Nms_per_rad) + " (pid.hpp)";
  if (key == "pid-integral-limit") return jointText(pid.integral_limit_Nm) + " (pid.hpp)";
  return "";
}

fs::path executableDir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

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

OUTPUT
  The trace (--out) is written to a temporary file in the same folder and
  renamed when the run succeeds: a failed run leaves no partial file and
  keeps an earlier one. Columns: t, theta_ref_1..3, theta_1..3, omega_1..3,
  sigma_1..3, u_1..3, u_eq_hat_1..3, F_flex_1..3, F_ext_1..3, tip_x, tip_y,
  tau_fault_2 (SI: s, rad, rad/s, N m, N, m); row k holds the state at
  t_k = k dt and the control applied on [t_k, t_k+1). Index 1 is MCP, 2 PIP,
  3 DIP.

EXIT STATUS
  0 success, 2 bad input (one line on stderr naming the flag, file, line or
  field), 1 the simulation or writing the trace failed.
)";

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

const char* toString(ControllerKind k) {
  switch (k) {
    case ControllerKind::smc:
      return "smc";
    case ControllerKind::smc_model:
      return "smc-model";
    case ControllerKind::ctc:
      return "ctc";
    case ControllerKind::pid:
      return "pid";
  }
  return "?";
}
const char* toString(FrictionKind k) { return k == FrictionKind::exact ? "exact" : "tanh"; }
const char* toString(IntegratorKind k) { return k == IntegratorKind::cvode ? "cvode" : "erk"; }
const char* toString(FilterStartKind k) { return k == FilterStartKind::gravity ? "gravity" : "zero"; }

ParseOutcome parseCommandLine(int argc, const char* const* argv, CliOptions& out) {
  CLI::App app{"finger_sim " FINGERSMC_VERSION
               ": simulate the sliding-mode control of a tendon-driven prosthetic finger (Yagiz, Arslan, "
               "Hacioglu 2007) and write a CSV trace. With no arguments it runs the paper scenario (spec 7).",
               "finger_sim"};
  app.set_version_flag("--version", "finger_sim " FINGERSMC_VERSION);
  app.footer(kHelpFooter);
  app.get_formatter()->column_width(34);

  // Every key is read as text and converted below, so that each bad value
  // gets our message; a repeated flag is found by its count.
  std::map<std::string, std::vector<std::string>> cli_values;
  std::map<std::string, CLI::Option*> cli_options;
  std::vector<std::string> config_paths;
  CLI::Option* config_opt =
      app.add_option("--config", config_paths,
                     "Read keys from FILE (format under CONFIG FILE below); flags given "
                     "on the command line override it")
          ->type_name("FILE")
          ->expected(1)
          ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
          ->allow_extra_args(false);
  for (const Key& k : kKeys) {
    const std::string flag = std::string("--") + k.name;
    CLI::Option* o = nullptr;
    const std::string help = k.help + libraryDefault(k.name);
    if (k.type_name[0] == '\0') {
      // Const: CLI11's add_flag(name, T&) takes a non-const string as the
      // variable to store the flag's value in, not as its description.
      const std::string& description = help;
      o = app.add_flag(flag, description)->disable_flag_override();
    } else {
      o = app.add_option(flag, cli_values[k.name], help)
              ->type_name(k.type_name)
              ->expected(1)
              ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
              ->allow_extra_args(false);
    }
    cli_options[k.name] = o;
  }

  // CLI11 2.1 reads "--dt=" as "--dt" and takes the next argument as its
  // value ("--dt= --out x" would set dt to "--out"): refuse it first.
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--") break;
    if (a.rfind("--", 0) == 0 && a.size() > 3 && a.back() == '=' && a.find('=') == a.size() - 1) {
      throw UsageError(a.substr(0, a.size() - 1) + ": missing value after '='");
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    std::cout << app.help();
    return ParseOutcome::exit_success;
  } catch (const CLI::CallForVersion& e) {
    std::cout << "finger_sim " FINGERSMC_VERSION "\n";
    return ParseOutcome::exit_success;
  } catch (const CLI::ParseError& e) {
    // CLI11 says "The following argument was not expected: --x" or
    // "--dt: 1 required S missing": one line already.
    std::string msg = e.what();
    for (char& c : msg) {
      if (c == '\n') c = ' ';
    }
    // "--dt: 1 required S missing" reads better as "--dt: missing value",
    // "no-fault was given a disallowed flag override" as "--no-fault: takes no value".
    const std::string override_text = " was given a disallowed flag override";
    const auto over = msg.find(override_text);
    if (over != std::string::npos) msg = "--" + msg.substr(0, over) + ": takes no value";
    const auto colon = msg.find(": ");
    if (msg.rfind("--", 0) == 0 && colon != std::string::npos && msg.size() > 8 &&
        msg.compare(msg.size() - 8, 8, " missing") == 0) {
      msg = msg.substr(0, colon) + ": missing value";
    }
    throw UsageError(msg + " (see --help)");
  }

  // Merge: the command line, then the config file for keys not given there.
  std::map<std::string, RawValue> raw;
  if (config_opt->count() > 1) fail(Source{"", 0, "config"}, "given more than once");
  for (const Key& k : kKeys) {
    const CLI::Option* o = cli_options[k.name];
    if (o->count() > 1) fail(Source{"", 0, k.name}, "given more than once");
    if (o->count() == 1) {
      raw[k.name] =
          RawValue{k.type_name[0] == '\0' ? "true" : cli_values[k.name].front(), Source{"", 0, k.name}};
    }
  }
  std::map<std::string, RawValue> from_file;
  if (config_opt->count() == 1) {
    const std::string& config_path = config_paths.front();
    if (config_path.empty()) fail(Source{"", 0, "config"}, "expected a file name (got an empty value)");
    out.config_path = config_path;
    from_file = readConfigFile(config_path);
  }
  auto fault_conflict = [&](const std::map<std::string, RawValue>& level) {
    const auto nf = level.find("no-fault");
    if (nf == level.end() || !parseBool(nf->second)) return;
    for (const char* other : {"fault-mu", "fault-time"}) {
      const auto it = level.find(other);
      if (it != level.end()) {
        fail(nf->second.source, std::string("conflicts with ") +
                                    (it->second.source.file.empty() ? "--" : "") + other +
                                    " (give one of them)");
      }
    }
  };
  fault_conflict(raw);
  fault_conflict(from_file);
  for (auto& [key, value] : from_file) {
    // A fault setting on the command line beats the opposite one in the
    // file: --fault-mu undoes the file's no-fault, --no-fault its fault-mu.
    const bool cli_fault_on = raw.count("fault-mu") || raw.count("fault-time");
    if (key == "no-fault" && cli_fault_on) continue;
    if ((key == "fault-mu" || key == "fault-time") && raw.count("no-fault")) continue;
    raw.emplace(key, value);
  }

  auto get = [&](const char* key) -> const RawValue* {
    const auto it = raw.find(key);
    return it == raw.end() ? nullptr : &it->second;
  };

  if (const RawValue* r = get("reference")) {
    if (cli::trimmed(r->text).empty()) fail(r->source, "expected a file name (got an empty value)");
    out.reference_path = r->text;
    out.reference_given = true;
  }
  if (const RawValue* r = get("out")) {
    if (cli::trimmed(r->text).empty()) fail(r->source, "expected a file name (got an empty value)");
    out.out_path = r->text;
  }
  if (const RawValue* r = get("duration")) out.duration_s = parsePositive(*r);
  if (const RawValue* r = get("dt")) out.dt_s = parsePositive(*r);
  if (const RawValue* r = get("lambda")) out.lambda_per_s = parseJointList(*r);
  if (const RawValue* r = get("gamma")) out.gamma_per_s = parseJointList(*r);
  if (const RawValue* r = get("filter-tau")) out.filter_tau_s = parseNonNegative(*r);
  if (const RawValue* r = get("fault-mu")) out.fault_mu_Nm = parseNonNegative(*r);
  if (const RawValue* r = get("fault-time")) out.fault_time_s = parseNonNegative(*r);
  if (const RawValue* r = get("no-fault")) out.fault_enabled = !parseBool(*r);
  if (!out.fault_enabled) out.fault_mu_Nm = 0.0;
  if (const RawValue* r = get("friction")) {
    static const std::pair<const char*, FrictionKind> c[] = {{"exact", FrictionKind::exact},
                                                             {"tanh", FrictionKind::tanh}};
    out.friction = parseChoice(*r, c);
  }
  if (const RawValue* r = get("init-ueq")) {
    static const std::pair<const char*, FilterStartKind> c[] = {{"gravity", FilterStartKind::gravity},
                                                                {"zero", FilterStartKind::zero}};
    out.init_ueq = parseChoice(*r, c);
  }
  if (const RawValue* r = get("model-scale")) out.model_scale = parsePositive(*r);
  if (const RawValue* r = get("gravity")) {
    const auto v = parseList(*r, 2, 2, Bound::any);
    out.gravity_mps2 = {v[0], v[1]};
  }
  if (const RawValue* r = get("controller")) {
    static const std::pair<const char*, ControllerKind> c[] = {{"smc", ControllerKind::smc},
                                                               {"smc-model", ControllerKind::smc_model},
                                                               {"ctc", ControllerKind::ctc},
                                                               {"pid", ControllerKind::pid}};
    out.controller = parseChoice(*r, c);
  }
  if (const RawValue* r = get("integrator")) {
    static const std::pair<const char*, IntegratorKind> c[] = {{"cvode", IntegratorKind::cvode},
                                                               {"erk", IntegratorKind::erk}};
    out.integrator = parseChoice(*r, c);
  }
  if (const RawValue* r = get("rtol")) out.rtol = parsePositive(*r);
  if (const RawValue* r = get("atol")) out.atol = parsePositive(*r);
  if (const RawValue* r = get("fit-order")) out.fit_order = parseWholeNumber(*r, 0, kFitMaxOrder);
  if (const RawValue* r = get("erk-steps")) {
    out.erk_fixed_steps = parseWholeNumber(*r, 0, fingersmc::sim::kMaxErkFixedStepsPerSample);
    if (out.integrator != IntegratorKind::erk) {
      fail(r->source,
           std::string("does not apply to --integrator ") + toString(out.integrator) + " (only to erk)");
    }
  }
  if (const RawValue* r = get("quiet")) out.quiet = parseBool(*r);
  if (const RawValue* r = get("boundary-layer")) out.boundary_layer_rad_s = parseJointList(*r);
  if (const RawValue* r = get("ctc-kp")) out.ctc_kp_per_s2 = parseJointList(*r);
  if (const RawValue* r = get("ctc-kd")) out.ctc_kd_per_s = parseJointList(*r);
  if (const RawValue* r = get("pid-kp")) out.pid_kp_Nm_per_rad = parseJointList(*r, Bound::non_negative);
  if (const RawValue* r = get("pid-ki")) out.pid_ki_Nm_per_rad_s = parseJointList(*r, Bound::non_negative);
  if (const RawValue* r = get("pid-kd")) out.pid_kd_Nms_per_rad = parseJointList(*r, Bound::non_negative);
  if (const RawValue* r = get("pid-integral-limit"))
    out.pid_integral_limit_Nm = parseJointList(*r, Bound::non_negative);
  if (const RawValue* r = get("pid-no-gravity-ff")) out.pid_gravity_feedforward = !parseBool(*r);

  // A gain the chosen controller does not have is an error, not silently
  // ignored: --gamma with --controller pid would change nothing.
  struct Applies {
    const char* key;
    std::initializer_list<ControllerKind> to;
  };
  using CK = ControllerKind;
  static const Applies kApplies[] = {{"lambda", {CK::smc, CK::smc_model}},
                                     {"gamma", {CK::smc, CK::smc_model}},
                                     {"filter-tau", {CK::smc}},
                                     {"init-ueq", {CK::smc}},
                                     {"boundary-layer", {CK::smc_model}},
                                     {"ctc-kp", {CK::ctc}},
                                     {"ctc-kd", {CK::ctc}},
                                     {"pid-kp", {CK::pid}},
                                     {"pid-ki", {CK::pid}},
                                     {"pid-kd", {CK::pid}},
                                     {"pid-integral-limit", {CK::pid}},
                                     {"pid-no-gravity-ff", {CK::pid}}};
  for (const Applies& a : kApplies) {
    const RawValue* r = get(a.key);
    if (r == nullptr || std::find(a.to.begin(), a.to.end(), out.controller) != a.to.end()) continue;
    std::string names;
    for (const CK kind : a.to) names += std::string(names.empty() ? "" : " and ") + toString(kind);
    fail(r->source, std::string("does not apply to --controller ") + toString(out.controller) + " (only to " +
                        names + ")");
  }

  // Run length: dt at most the duration, at most kMaxSamples intervals
  // (the ratio is checked in double first: a tiny dt overflows a long).
  const RawValue* dt_raw = get("dt");
  const Source dt_src =
      dt_raw ? dt_raw->source : (get("duration") ? get("duration")->source : Source{"", 0, "dt"});
  if (out.dt_s > out.duration_s) {
    fail(dt_src, cli::shortestNumber(out.dt_s) + " s is longer than the duration " +
                     cli::shortestNumber(out.duration_s) + " s");
  }
  const double ratio = out.duration_s / out.dt_s;
  if (!(ratio <= static_cast<double>(kMaxSamples))) {
    // About 600 bytes per trace row and 40 us of CVODE per sample.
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
    fail(dt_src, msg.str());
  }

  if (!out.reference_given) {
    out.reference_path = defaultReferencePath();
    if (out.reference_path.empty()) {
      fail(Source{"", 0, "reference"},
           "no default reference data found (looked in <exe>/../share/fingersmc/ and the source tree's "
           "data/); give --reference PATH");
    }
  }
  return ParseOutcome::run;
}

}  // namespace finger_sim
