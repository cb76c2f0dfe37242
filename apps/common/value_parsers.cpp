// SPDX-License-Identifier: BSD-3-Clause
#include "value_parsers.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

#include "cli_text.hpp"

namespace fingersmc::cli {

std::string Domain::help(const std::string& metavar) const {
  if (bounded) {
    const std::string lo_text = compactNumber(lo);
    const std::string hi_text = compactNumber(hi);
    if (hi_closed) return lo_text + ".." + hi_text;
    return lo_text + " <= " + metavar + " < " + hi_text;
  }
  if (sign == Sign::positive) return "> 0";
  if (sign == Sign::non_negative) return ">= 0";
  return "";
}

void Domain::check(double v, const std::string& text, const Source& s, const std::string& what) const {
  const std::string got = " (got " + text + ")";
  if (sign == Sign::positive && !(v > 0.0)) fail(s, what + "must be positive" + got);
  if (sign == Sign::non_negative && v < 0.0) fail(s, what + "must not be negative" + got);
  if (!bounded) return;
  const bool above_lo = lo_closed ? v >= lo : v > lo;
  const bool below_hi = hi_closed ? v <= hi : v < hi;
  if (above_lo && below_hi) return;
  const std::string lo_text = shortestNumber(lo);
  const std::string hi_text = shortestNumber(hi);
  if (hi_closed) fail(s, what + "must be between " + lo_text + " and " + hi_text + got);
  fail(s, what + "must be at least " + lo_text + " and below " + hi_text + got);
}

double parseNumber(const std::string& text, const Source& s) {
  const std::string t = trimmed(text);
  if (t.empty()) fail(s, "expected a number (got an empty value)");
  const char* b = t.data();
  if (*b == '+') ++b;
  double v = 0.0;
  const auto r = std::from_chars(b, t.data() + t.size(), v);
  if (r.ec == std::errc::result_out_of_range) fail(s, "number out of range (got " + quoted(t) + ")");
  if (r.ec != std::errc() || r.ptr != t.data() + t.size())
    fail(s, "expected a number (got " + quoted(t) + ")");
  if (!std::isfinite(v)) fail(s, "must be a finite number (got " + quoted(t) + ")");
  return v;
}

double parseNumber(const RawValue& r, const Domain& d) {
  const double v = parseNumber(r.text, r.source);
  d.check(v, trimmed(r.text), r.source);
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

std::vector<double> parseList(const RawValue& r, std::size_t n_a, std::size_t n_b, const Domain& d) {
  const auto parts = splitCommas(r.text);
  if (parts.size() != n_a && parts.size() != n_b) {
    std::string want = std::to_string(n_a);
    if (n_b != n_a) want += " or " + std::to_string(n_b);
    fail(r.source, "expected " + want + " comma-separated numbers (got " + std::to_string(parts.size()) +
                       " in " + quoted(r.text) + ")");
  }
  std::vector<double> v;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const double x = parseNumber(parts[i], r.source);
    d.check(x, trimmed(parts[i]), r.source, "value " + std::to_string(i + 1) + " ");
    v.push_back(x + 0.0);
  }
  return v;
}

JointVector<double> parseJointList(const RawValue& r, const Domain& d) {
  const auto v = parseList(r, 1, 3, d);
  if (v.size() == 1) return JointVector<double>::Constant(v[0]);
  return {v[0], v[1], v[2]};
}

namespace {

template <class Int>
Int parseWholeIn(const RawValue& r, Int lo, Int hi) {
  const std::string t = trimmed(r.text);
  Int v = 0;
  const auto res = std::from_chars(t.data(), t.data() + t.size(), v);
  if (t.empty() || res.ec == std::errc::invalid_argument || res.ptr != t.data() + t.size()) {
    fail(r.source, "expected a whole number (got " + quoted(t) + ")");
  }
  // A number too large for the type is out of the range as well.
  if (res.ec == std::errc::result_out_of_range || v < lo || v > hi) {
    fail(r.source,
         "must be between " + std::to_string(lo) + " and " + std::to_string(hi) + " (got " + t + ")");
  }
  return v;
}

}  // namespace

long long parseWhole(const RawValue& r, long long lo, long long hi) { return parseWholeIn(r, lo, hi); }

std::uint64_t parseWholeUnsigned(const RawValue& r, std::uint64_t lo, std::uint64_t hi) {
  return parseWholeIn(r, lo, hi);
}

bool parseBool(const RawValue& r) {
  const std::string t = trimmed(r.text);
  if (t == "true" || t == "1") return true;
  if (t == "false" || t == "0") return false;
  fail(r.source, "expected true or false (got " + quoted(t) + ")");
}

Range parseRange(const RawValue& r, const Domain& d) {
  const auto parts = splitCommas(r.text);
  if (parts.size() != 1 && parts.size() != 2) {
    fail(r.source, "expected a value or MIN,MAX (got " + std::to_string(parts.size()) + " values in " +
                       quoted(r.text) + ")");
  }
  Range range;
  range.min = parseNumber(parts[0], r.source) + 0.0;
  range.max = parts.size() == 2 ? parseNumber(parts[1], r.source) + 0.0 : range.min;
  d.check(range.min, shortestNumber(range.min), r.source, parts.size() == 2 ? "MIN " : "");
  d.check(range.max, shortestNumber(range.max), r.source, "MAX ");
  if (range.min > range.max) {
    fail(r.source, "MIN " + shortestNumber(range.min) + " is above MAX " + shortestNumber(range.max));
  }
  return range;
}

void failChoice(const RawValue& r, const std::string& names) {
  fail(r.source, "expected one of " + names + " (got " + quoted(trimmed(r.text)) + ")");
}

}  // namespace fingersmc::cli
