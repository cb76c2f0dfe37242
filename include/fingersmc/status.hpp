// SPDX-License-Identifier: BSD-3-Clause
// Status codes of calls that can fail, a fixed-capacity list of
// validation problems and the checks that fill it (no heap, no exceptions:
// usable in firmware).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace fingersmc {

/// Outcome of a call that can fail or degrade.
enum class Status : std::uint8_t {
  ok = 0,            ///< Everything as asked.
  invalid_argument,  ///< An argument or option is out of its domain.
  clipped,           ///< A limit was active: the result differs from the request.
  singular,          ///< The geometry makes the request unsolvable.
  non_finite,        ///< An input was NaN or infinite; a safe value was used.
};

/// A short, stable name for a status ("ok", "clipped", ...).
constexpr const char* toString(Status s) noexcept {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::invalid_argument:
      return "invalid_argument";
    case Status::clipped:
      return "clipped";
    case Status::singular:
      return "singular";
    case Status::non_finite:
      return "non_finite";
  }
  return "unknown";
}

/// One problem found by a validation: which field (and which joint, for a
/// per-joint field), what is wrong, and the offending value.
struct ValidationIssue {
  const char* field = "";    ///< e.g. "mass_kg", "lambda"
  int index = -1;            ///< joint 0..2 for per-joint fields, else -1
  const char* problem = "";  ///< e.g. "must be positive and finite"
  double value = 0.0;        ///< the value that was rejected
};

/// The problems a validation found, up to a fixed capacity (the rest are
/// counted, not stored). Empty means valid.
class ValidationReport {
 public:
  static constexpr int kCapacity = 32;

  void add(const char* field, int index, const char* problem, double value) noexcept {
    if (stored_ < kCapacity) {
      issues_[static_cast<std::size_t>(stored_)] = ValidationIssue{field, index, problem, value};
      ++stored_;
    }
    ++total_;
  }
  /// Appends another report's issues, with their field names kept.
  void append(const ValidationReport& other) noexcept {
    for (int i = 0; i < other.size(); ++i) {
      const ValidationIssue& v = other[i];
      add(v.field, v.index, v.problem, v.value);
    }
    total_ += other.total_ - other.stored_;
  }

  [[nodiscard]] bool ok() const noexcept { return total_ == 0; }
  /// Number of stored issues (at most kCapacity).
  [[nodiscard]] int size() const noexcept { return stored_; }
  /// Number of issues found, stored or not.
  [[nodiscard]] int total() const noexcept { return total_; }
  const ValidationIssue& operator[](int i) const noexcept { return issues_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] Status status() const noexcept { return ok() ? Status::ok : Status::invalid_argument; }

 private:
  std::array<ValidationIssue, kCapacity> issues_{};
  int stored_ = 0;
  int total_ = 0;
};

// The rules the validations share, one per kind of field, so that a field
// of a kind is checked and described alike everywhere. Each adds one issue
// when `x` breaks its rule (index -1 for a field that is not per joint) and
// returns true when `x` passes. NaN breaks every rule.

/// A gain, rate or time that must be a positive number.
template <class Scalar>
bool checkPositiveFinite(ValidationReport& r, const char* field, Scalar x, int index = -1) noexcept {
  using std::isfinite;
  const bool ok = isfinite(x) && x > Scalar(0);
  if (!ok) r.add(field, index, "must be positive and finite", static_cast<double>(x));
  return ok;
}

/// A gain or time that may be zero (the term it weighs is then off).
template <class Scalar>
bool checkNonNegativeFinite(ValidationReport& r, const char* field, Scalar x, int index = -1) noexcept {
  using std::isfinite;
  const bool ok = isfinite(x) && x >= Scalar(0);
  if (!ok) r.add(field, index, "must be finite and not negative", static_cast<double>(x));
  return ok;
}

/// A bound that must be positive and may be infinite.
template <class Scalar>
bool checkPositive(ValidationReport& r, const char* field, Scalar x, int index = -1) noexcept {
  const bool ok = x > Scalar(0);
  if (!ok) r.add(field, index, "must be positive", static_cast<double>(x));
  return ok;
}

/// An optional upper limit on a magnitude: positive, infinity for no limit.
template <class Scalar>
bool checkLimit(ValidationReport& r, const char* field, Scalar x, int index = -1) noexcept {
  const bool ok = x > Scalar(0);
  if (!ok) r.add(field, index, "must be positive (infinity for no limit)", static_cast<double>(x));
  return ok;
}

/// An optional bound that may also be zero (the quantity it bounds is then
/// held at zero): not negative, infinity for no limit.
template <class Scalar>
bool checkNonNegativeLimit(ValidationReport& r, const char* field, Scalar x, int index = -1) noexcept {
  const bool ok = x >= Scalar(0);
  if (!ok) r.add(field, index, "must not be negative (infinity for no limit)", static_cast<double>(x));
  return ok;
}

/// Any value that must be a number.
template <class Scalar>
bool checkFinite(ValidationReport& r, const char* field, Scalar x, int index = -1) noexcept {
  using std::isfinite;
  const bool ok = isfinite(x);
  if (!ok) r.add(field, index, "must be finite", static_cast<double>(x));
  return ok;
}

}  // namespace fingersmc
