// SPDX-License-Identifier: BSD-3-Clause
// The default reference of the tests: the sixth-order fit (spec 6) of the
// repository's data/index_finger_closing.csv, read and fitted once per
// test executable.
#pragma once

#include <string>

#include "fingersmc/io/reference_fit.hpp"

namespace fingersmc::test {

/// The paper scenario's reference trajectory (spec 6, 7).
inline const PolynomialReference<double>& paperReference() {
  static const PolynomialReference<double> p =
      io::fitReference(
          io::readReferenceCsv(std::string(FINGERSMC_SOURCE_DIR) + "/data/index_finger_closing.csv"))
          .polynomial;
  return p;
}

}  // namespace fingersmc::test
