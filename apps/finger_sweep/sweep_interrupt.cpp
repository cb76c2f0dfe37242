// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_interrupt.hpp"

#include <csignal>

namespace finger_sweep {
namespace {

// Lock-free atomics: the only state a signal handler may touch.
std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "a signal handler may only use lock-free atomics");

extern "C" void requestStop(int sig) {
  g_signal.store(sig);
  g_stop.store(true);
  // sigaction is async-signal-safe: the next signal ends the process.
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
}

}  // namespace

StopOnSignal::StopOnSignal() {
  g_stop.store(false);
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = requestStop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &g_previous_int);
  ::sigaction(SIGTERM, &sa, &g_previous_term);
}

StopOnSignal::~StopOnSignal() {
  ::sigaction(SIGINT, &g_previous_int, nullptr);
  ::sigaction(SIGTERM, &g_previous_term, nullptr);
}

const std::atomic<bool>& StopOnSignal::flag() noexcept { return g_stop; }
void StopOnSignal::request() noexcept { g_stop.store(true); }
int StopOnSignal::signal() noexcept { return g_signal.load(); }

const char* signalName(int sig) noexcept {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

}  // namespace finger_sweep
