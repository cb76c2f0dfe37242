// SPDX-License-Identifier: BSD-3-Clause
// The trace CSV of finger_sim: one row per control sample, every number in
// shortest round-trip form (std::to_chars), written through the shared
// atomic writer (apps/common/atomic_output.hpp): a failed run leaves no
// partial file and keeps an earlier one; "-" is standard output.
#pragma once

#include <array>
#include <string>

#include "atomic_output.hpp"

namespace finger_sim {

/// The trace's columns, in order (SI units: s, rad, rad/s, N m, N, m).
/// Index 1 is MCP, 2 PIP, 3 DIP.
inline constexpr const char* kTraceHeader =
    "t,theta_ref_1,theta_ref_2,theta_ref_3,theta_1,theta_2,theta_3,omega_1,omega_2,omega_3,"
    "sigma_1,sigma_2,sigma_3,u_1,u_2,u_3,u_eq_hat_1,u_eq_hat_2,u_eq_hat_3,F_flex_1,F_flex_2,"
    "F_flex_3,F_ext_1,F_ext_2,F_ext_3,tip_x,tip_y,tau_fault_2";
inline constexpr int kTraceColumns = 28;

/// One trace row, the columns of kTraceHeader in order.
using TraceRow = std::array<double, kTraceColumns>;

using fingersmc::cli::OutputPathError;
using fingersmc::cli::OutputWriteError;

/// Streams the header and the rows into an AtomicOutput.
class TraceWriter {
 public:
  /// Checks the target and creates the temporary file; throws
  /// OutputPathError naming `flag` (e.g. "--out"). A non-empty
  /// `extra_column` is one more column after kTraceHeader's (--pil's
  /// fw_step_cycles); without it the header is kTraceHeader alone.
  TraceWriter(const std::string& target, const std::string& flag, const std::string& extra_column = "");

  /// Appends one row (buffered). Throws OutputWriteError.
  void write(const TraceRow& row) { writeLine(row, nullptr); }
  /// Appends one row and the extra column's value.
  void write(const TraceRow& row, double extra) { writeLine(row, &extra); }
  /// Renames the finished trace onto the target. Throws OutputWriteError.
  void commit() { out_.commit(); }

  bool toStandardOutput() const noexcept { return out_.toStandardOutput(); }
  long long rows() const noexcept { return rows_; }

 private:
  void writeLine(const TraceRow& row, const double* extra);

  fingersmc::cli::AtomicOutput out_;
  long long rows_ = 0;
};

/// Formats one double as std::to_chars' shortest round-trip text into
/// `out` (at least 32 chars); returns the end. Exposed for the tests.
char* formatShortest(char* out, double x) noexcept;

}  // namespace finger_sim
