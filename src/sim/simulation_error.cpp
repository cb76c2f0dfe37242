// SPDX-License-Identifier: BSD-3-Clause
// Text of validation reports; interning of prefixed field names.
#include "fingersmc/sim/simulation_error.hpp"

#include <charconv>
#include <mutex>
#include <set>

namespace fingersmc::sim {

namespace {
std::string formatNumber(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// ValidationIssue::field is a const char* (the core has no heap), so a
// prefixed name must outlive the report: keep one copy per distinct name.
const char* intern(const std::string& name) {
  static std::mutex mutex;
  static std::set<std::string> names;
  const std::lock_guard<std::mutex> lock(mutex);
  return names.insert(name).first->c_str();
}
}  // namespace

std::string describe(const ValidationReport& report, const std::string& prefix) {
  std::string out;
  for (int i = 0; i < report.size(); ++i) {
    const ValidationIssue& v = report[i];
    if (!out.empty()) out += "; ";
    out += prefix;
    out += v.field;
    if (v.index >= 0) out += "[" + std::to_string(v.index) + "]";
    out += ": ";
    out += v.problem;
    out += " (got " + formatNumber(v.value) + ")";
  }
  if (report.total() > report.size()) {
    out += "; and " + std::to_string(report.total() - report.size()) + " more";
  }
  return out;
}

void appendPrefixed(ValidationReport& report, const ValidationReport& sub, const char* prefix) {
  for (int i = 0; i < sub.size(); ++i) {
    const ValidationIssue& v = sub[i];
    report.add(intern(std::string(prefix) + v.field), v.index, v.problem, v.value);
  }
  for (int i = sub.size(); i < sub.total(); ++i)
    report.add(intern(std::string(prefix) + "..."), -1, "more issues", 0.0);
}

}  // namespace fingersmc::sim
