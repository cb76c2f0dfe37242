// SPDX-License-Identifier: BSD-3-Clause
// The value forms of both command lines: finite numbers, whole numbers in
// a range, one value or one per joint, MIN,MAX ranges, choices and
// booleans. Each refusal names the value's source (usage_error.hpp); a
// Domain is both the check and the text --help shows for it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cli_text.hpp"
#include "fingersmc/types.hpp"
#include "usage_error.hpp"

namespace fingersmc::cli {

/// The values a number may take: a sign condition, optionally narrowed to
/// an interval. help() is the text --help prints, check() refuses with the
/// matching message, so that the two cannot differ.
struct Domain {
  enum class Sign { any, positive, non_negative };
  Sign sign = Sign::any;
  bool bounded = false;  ///< then also lo <= x (lo < x if !lo_closed) and x <= hi (< if !hi_closed)
  double lo = 0.0;
  double hi = 0.0;
  bool lo_closed = true;
  bool hi_closed = true;

  static Domain any() { return {}; }
  static Domain positive() { return {Sign::positive}; }
  static Domain nonNegative() { return {Sign::non_negative}; }
  /// [lo, hi] (hi_closed) or [lo, hi) within the sign condition.
  static Domain interval(Sign sign, double lo, double hi, bool hi_closed) {
    return {sign, true, lo, hi, true, hi_closed};
  }

  /// "> 0", ">= 0", "0..1", "0 <= X < 1" (X: the metavariable).
  std::string help(const std::string& metavar) const;
  /// Throws at s with "<what>must be positive (got <text>)" and the like;
  /// `what` is "" or "value 2 " or "MIN ".
  void check(double v, const std::string& text, const Source& s, const std::string& what = "") const;
};

/// A finite double, all of the text (std::from_chars: "0x10", "1e",
/// "1.5s" and "" are refused); -0 becomes +0.
double parseNumber(const std::string& text, const Source& s);

/// A number in the domain.
double parseNumber(const RawValue& r, const Domain& d);

/// The comma-separated parts of text ("1,,3" has an empty second part).
std::vector<std::string> splitCommas(const std::string& text);

/// n_a or n_b comma-separated numbers, each in the domain.
std::vector<double> parseList(const RawValue& r, std::size_t n_a, std::size_t n_b, const Domain& d);

/// One value for all joints or MCP,PIP,DIP, each in the domain.
JointVector<double> parseJointList(const RawValue& r, const Domain& d);

/// A whole number in [lo, hi] (signed or unsigned 64-bit arithmetic).
long long parseWhole(const RawValue& r, long long lo, long long hi);
std::uint64_t parseWholeUnsigned(const RawValue& r, std::uint64_t lo, std::uint64_t hi);

/// true/1 or false/0.
bool parseBool(const RawValue& r);

/// A fixed value "V" or a uniform range "MIN,MAX", each end in the domain.
struct Range {
  double min = 0.0;
  double max = 0.0;
};
Range parseRange(const RawValue& r, const Domain& d);

/// The names of an enum's values, in the order --help lists them.
template <class Enum>
using ChoiceTable = std::vector<std::pair<const char*, Enum>>;

/// "a, b, c" (the names of a table).
template <class Enum>
std::string choiceNames(const ChoiceTable<Enum>& table, const char* sep = ", ") {
  std::string names;
  for (const auto& c : table) names += (names.empty() ? "" : sep) + std::string(c.first);
  return names;
}

/// The name of a value ("?" when the table lacks it).
template <class Enum>
const char* choiceName(const ChoiceTable<Enum>& table, Enum v) {
  for (const auto& c : table) {
    if (c.second == v) return c.first;
  }
  return "?";
}

/// Throws "expected one of <names> (got '<text>')".
[[noreturn]] void failChoice(const RawValue& r, const std::string& names);

/// One of the table's names.
template <class Enum>
Enum parseChoice(const RawValue& r, const ChoiceTable<Enum>& table) {
  const std::string t = trimmed(r.text);
  for (const auto& c : table) {
    if (t == c.first) return c.second;
  }
  failChoice(r, choiceNames(table));
}

}  // namespace fingersmc::cli
