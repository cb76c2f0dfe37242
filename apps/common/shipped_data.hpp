// SPDX-License-Identifier: BSD-3-Clause
// Where the command lines find the shipped reference data by default.
#pragma once

#include <string>

namespace fingersmc::cli {

/// The default reference file: <exe>/../share/fingersmc/index_finger_closing.csv
/// when installed, else the source tree's data/ folder (compile definition
/// FINGERSMC_SOURCE_DATA_DIR). Empty when neither exists.
std::string defaultReferencePath();

}  // namespace fingersmc::cli
