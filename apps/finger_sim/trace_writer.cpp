// SPDX-License-Identifier: BSD-3-Clause
#include "trace_writer.hpp"

#include <charconv>

namespace finger_sim {

char* formatShortest(char* out, double x) noexcept {
  // 32 chars hold any shortest double ("-2.2250738585072014e-308" is 24).
  return std::to_chars(out, out + 32, x).ptr;
}

TraceWriter::TraceWriter(const std::string& target, const std::string& flag, const std::string& extra_column)
    : out_(target, flag) {
  out_.write(kTraceHeader);
  if (!extra_column.empty()) out_.write("," + extra_column);
  out_.write("\n");
}

void TraceWriter::writeLine(const TraceRow& row, const double* extra) {
  char line[(kTraceColumns + 1) * 33];
  char* p = line;
  for (int i = 0; i < kTraceColumns; ++i) {
    if (i > 0) *p++ = ',';
    p = formatShortest(p, row[static_cast<std::size_t>(i)]);
  }
  if (extra != nullptr) {
    *p++ = ',';
    p = formatShortest(p, *extra);
  }
  *p++ = '\n';
  out_.write(std::string_view(line, static_cast<std::size_t>(p - line)));
  ++rows_;
}

}  // namespace finger_sim
