// SPDX-License-Identifier: BSD-3-Clause
// SIGINT and SIGTERM during a sweep: a request to stop, not an immediate
// exit, so that the runs under way are abandoned cleanly and the journal is
// synced before the process ends (it then exits 128 + the signal). A second
// signal gets the handler that was installed before (the temporary output
// file's clean-up), so a stuck sweep can still be ended at once.
#pragma once

#include <atomic>

namespace finger_sweep {

class StopOnSignal {
 public:
  /// Installs the handlers for SIGINT and SIGTERM.
  StopOnSignal();
  /// Restores the handlers that were installed before.
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;

  /// True once a stop is requested (by a signal or by request()).
  static const std::atomic<bool>& flag() noexcept;
  /// Asks the sweep to stop without a signal (e.g. the journal failed).
  static void request() noexcept;
  /// The signal that asked to stop; 0 if none did.
  static int signal() noexcept;
};

/// "SIGINT", "SIGTERM" or "a signal".
const char* signalName(int sig) noexcept;

}  // namespace finger_sweep
