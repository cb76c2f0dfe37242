// SPDX-License-Identifier: BSD-3-Clause
// A value the library's validate() refuses, reported as the user typed it:
// the option that sets the refused field names it (OptionInfo::fields).
#pragma once

#include <string>
#include <vector>

#include "fingersmc/status.hpp"
#include "option_info.hpp"

namespace fingersmc::cli {

/// The first issue of a failed report as one line: "--rtol: must be ... (got
/// 2)", "--lambda: value 2 must be ... (got 0)"; a field no option sets is
/// named as "scenario field 'x'". "(and N more)" counts the other issues.
std::string refusalLine(const std::vector<OptionInfo>& options, const ValidationReport& report);

}  // namespace fingersmc::cli
