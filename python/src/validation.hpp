// SPDX-License-Identifier: BSD-3-Clause
// A ValidationReport as the one-line text of the C++ side
// ("mass_kg[0]: must be positive (got -1)", issues joined by "; "), raised
// as ValueError.
#pragma once

#include <nanobind/nanobind.h>

#include <charconv>
#include <cstring>
#include <string>

#include "fingersmc/status.hpp"

namespace fingersmc::py {

/// Shortest round-trip text of a double, as the CLIs print numbers.
inline std::string formatNumber(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

/// True for the fields of Params, which a controller's report names
/// without their "model." prefix.
inline bool isParamsField(const char* field) {
  static const char* const kNames[] = {"mass_kg",     "inertia_kgm2",     "length_m",
                                       "com_m",       "attach_m",         "diameter_m",
                                       "viscous_Nms", "tendon_angle_rad", "gravity_mps2"};
  for (const char* n : kNames)
    if (std::strcmp(n, field) == 0) return true;
  return false;
}

/// "prefix.field[i]: problem (got v)" for each issue, joined by "; ".
inline std::string describe(const ValidationReport& report, const std::string& prefix) {
  std::string out;
  for (int i = 0; i < report.size(); ++i) {
    const ValidationIssue& v = report[i];
    if (!out.empty()) out += "; ";
    out += prefix;
    if (!prefix.empty() && isParamsField(v.field)) out += "model.";
    out += v.field;
    if (v.index >= 0) out += "[" + std::to_string(v.index) + "]";
    out += ": ";
    out += v.problem;
    out += " (got " + formatNumber(v.value) + ")";
  }
  if (report.total() > report.size())
    out += "; and " + std::to_string(report.total() - report.size()) + " more";
  return out;
}

/// Raises ValueError with the report's text unless it is empty.
inline void raiseIfInvalid(const ValidationReport& report, const std::string& prefix) {
  if (!report.ok()) throw nanobind::value_error(describe(report, prefix).c_str());
}

}  // namespace fingersmc::py
