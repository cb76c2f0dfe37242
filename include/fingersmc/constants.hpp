// SPDX-License-Identifier: BSD-3-Clause
// Mathematical constants of the library, written once.
#pragma once

namespace fingersmc {

/// pi and the angle conversions in the scalar type of the caller. Each is
/// the double value rounded once to Scalar (for double: the double nearest
/// the exact value, for float: that double rounded to float), so a
/// conversion gives the same bits wherever it is written.
template <class Scalar>
struct Constants {
  static constexpr Scalar pi = static_cast<Scalar>(3.14159265358979323846);
  /// 2 pi: one turn [rad].
  static constexpr Scalar two_pi = static_cast<Scalar>(2.0 * 3.14159265358979323846);
  /// pi / 180: radians per degree.
  static constexpr Scalar deg_to_rad = static_cast<Scalar>(3.14159265358979323846 / 180.0);
  /// 180 / pi: degrees per radian.
  static constexpr Scalar rad_to_deg = static_cast<Scalar>(180.0 / 3.14159265358979323846);
};

}  // namespace fingersmc
