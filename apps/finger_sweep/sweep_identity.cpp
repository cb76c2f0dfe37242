// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_identity.hpp"

#include <fstream>
#include <iterator>
#include <utility>
#include <vector>

#include "cli_text.hpp"
#include "crc32.hpp"

#ifndef FINGERSMC_VERSION
#define FINGERSMC_VERSION "unknown"
#endif

namespace finger_sweep {
namespace {

namespace cli = fingersmc::cli;

std::string num(double v) { return cli::shortestNumber(v); }
std::string range(const Range& r) { return r.min == r.max ? num(r.min) : num(r.min) + "," + num(r.max); }

void add(std::string& s, const char* key, const std::string& value) {
  if (!s.empty()) s += ' ';
  s += key;
  s += '=';
  s += value;
}

std::vector<std::pair<std::string, std::string>> fields(const std::string& line) {
  std::vector<std::pair<std::string, std::string>> out;
  std::size_t i = 0;
  while (i < line.size()) {
    std::size_t end = line.find(' ', i);
    if (end == std::string::npos) end = line.size();
    const std::string f = line.substr(i, end - i);
    const std::size_t eq = f.find('=');
    if (eq != std::string::npos) out.emplace_back(f.substr(0, eq), f.substr(eq + 1));
    i = end + 1;
  }
  return out;
}

}  // namespace

std::string sweepIdentity(const SweepOptions& o) {
  std::ifstream in(o.reference_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw UsageError("--reference: cannot read '" + o.reference_path + "'");
  const DrawRanges& r = o.ranges;
  std::string s;
  add(s, "version", FINGERSMC_VERSION);
  add(s, "seed", std::to_string(o.seed));
  add(s, "first-run", std::to_string(o.first_run));
  add(s, "runs", std::to_string(o.runs));
  add(s, "duration", num(o.duration_s));
  add(s, "dt", num(o.dt_s));
  add(s, "controller", fingersmc::sim::controllerName(o.controller));
  add(s, "integrator", integratorName(o.integrator));
  add(s, "rtol", num(effectiveRtol(o)));
  add(s, "atol", o.atol ? num(*o.atol) : "default");
  add(s, "erk-steps", std::to_string(o.erk_fixed_steps));
  add(s, "etd-steps", std::to_string(o.etd_steps));
  add(s, "max-angle", cli::maxAngleText(o.divergence.max_abs_angle_rad));
  add(s, "max-faults", std::to_string(o.divergence.max_consecutive_faults));
  add(s, "model-error", num(r.model_error_fraction));
  add(s, "fault", o.fault_enabled ? "on" : "off");
  add(s, "fault-mu", range(r.fault_mu_Nm));
  add(s, "fault-time", range(r.fault_time_s));
  add(s, "angle-noise", range(r.angle_noise_std_rad));
  add(s, "rate-noise", range(r.rate_noise_std_rad_s));
  add(s, "quantum", range(r.angle_quantum_rad));
  add(s, "delay-probability", num(r.delay_probability));
  add(s, "force-limit", r.force_limited ? range(r.force_limit_N) : "none");
  add(s, "bounds", num(o.bounds_deg(0)) + "," + num(o.bounds_deg(1)) + "," + num(o.bounds_deg(2)));
  add(s, "reference", std::to_string(bytes.size()) + ":" + crc32Hex(crc32(bytes)));
  return s;
}

std::string shardField(const Shard& shard) {
  return "shard=" + (shard.active() ? std::to_string(shard.index) + "/" + std::to_string(shard.count) : "-");
}

std::string identityDifference(const std::string& theirs, const std::string& ours,
                               const std::string& there_name, const std::string& here_name) {
  const auto a = fields(theirs);
  const auto b = fields(ours);
  for (const auto& [key, value] : b) {
    const std::string there = identityField(theirs, key);
    if (there == value) continue;
    const std::string name = key == "version" ? "the version" : key == "fault" ? "the fault" : "--" + key;
    const std::string shown = key == "reference" ? " (bytes:CRC-32)" : "";
    return name + " is " + (there.empty() ? "absent" : cli::quoted(there)) + " " + there_name + ", " +
           cli::quoted(value) + " " + here_name + shown;
  }
  for (const auto& [key, value] : a) {
    if (identityField(ours, key).empty())
      return "the field '" + key + "' " + there_name + " is unknown " + here_name;
  }
  return "";
}

std::string identityField(const std::string& line, const std::string& key) {
  for (const auto& [k, v] : fields(line)) {
    if (k == key) return v;
  }
  return "";
}

}  // namespace finger_sweep
