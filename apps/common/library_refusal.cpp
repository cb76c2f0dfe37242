// SPDX-License-Identifier: BSD-3-Clause
#include "library_refusal.hpp"

#include "cli_text.hpp"
#include "option_parser.hpp"

namespace fingersmc::cli {

std::string refusalLine(const std::vector<OptionInfo>& options, const ValidationReport& report) {
  const ValidationIssue& v = report[0];
  const std::string field = v.field;
  const std::string flag = flagOfField(options, field);
  std::string line = flag.empty() ? "scenario field '" + field + "': " : flag + ": ";
  if (v.index >= 0) line += "value " + std::to_string(v.index + 1) + " ";
  line += std::string(v.problem) + " (got " + shortestNumber(v.value) + ")";
  if (report.total() > 1) line += " (and " + std::to_string(report.total() - 1) + " more)";
  return line;
}

}  // namespace fingersmc::cli
