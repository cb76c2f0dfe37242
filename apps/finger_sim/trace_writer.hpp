// SPDX-License-Identifier: BSD-3-Clause
// The trace CSV of finger_sim (issue 4): one row per control sample, every
// number in shortest round-trip form (std::to_chars), written to a
// temporary file in the target's folder and renamed only on success, so a
// failed run leaves no partial file and keeps an earlier one.
#pragma once

#include <array>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace finger_sim {

/// The trace's columns, in order (issue 4; SI units: s, rad, rad/s, N m,
/// N, m). Index 1 is MCP, 2 PIP, 3 DIP.
inline constexpr const char* kTraceHeader =
    "t,theta_ref_1,theta_ref_2,theta_ref_3,theta_1,theta_2,theta_3,omega_1,omega_2,omega_3,"
    "sigma_1,sigma_2,sigma_3,u_1,u_2,u_3,u_eq_hat_1,u_eq_hat_2,u_eq_hat_3,F_flex_1,F_flex_2,"
    "F_flex_3,F_ext_1,F_ext_2,F_ext_3,tip_x,tip_y,tau_fault_2";
inline constexpr int kTraceColumns = 28;

/// One trace row, the columns of kTraceHeader in order.
using TraceRow = std::array<double, kTraceColumns>;

/// The output path cannot be used (a directory, a missing folder, no
/// permission): bad input, exit status 2.
class OutputPathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Writing failed midway (disk full, I/O error): exit status 1.
class OutputWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Streams rows into `<folder>/.<name>.<pid>.<n>.tmp` and renames it to the
/// target in commit(). Until then the target is untouched; destroying an
/// uncommitted writer removes the temporary file. SIGINT and SIGTERM remove
/// it too (see installInterruptCleanup).
class TraceWriter {
 public:
  /// Checks the target and creates the temporary file; throws
  /// OutputPathError naming `flag` (e.g. "--out") when the target is a
  /// directory, its folder is missing or not writable.
  TraceWriter(const std::string& target, const std::string& flag);
  ~TraceWriter();
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  /// Appends one row (buffered). Throws OutputWriteError.
  void write(const TraceRow& row);
  /// Flushes, closes and renames onto the target. Throws OutputWriteError.
  void commit();
  /// Removes the temporary file without touching the target.
  void discard() noexcept;

  const std::string& target() const noexcept { return target_; }
  const std::string& temporaryPath() const noexcept { return temp_; }
  long long rows() const noexcept { return rows_; }

 private:
  void flushBuffer();

  std::string target_;
  std::string temp_;
  std::FILE* file_ = nullptr;
  std::string buffer_;
  long long rows_ = 0;
  bool committed_ = false;
};

/// Formats one double as std::to_chars' shortest round-trip text into
/// `out` (at least 32 chars); returns the end. Exposed for the tests.
char* formatShortest(char* out, double x) noexcept;

/// Installs SIGINT/SIGTERM handlers that unlink the live writer's temporary
/// file before the process ends (async-signal-safe: unlink and _exit only).
void installInterruptCleanup() noexcept;

}  // namespace finger_sim
