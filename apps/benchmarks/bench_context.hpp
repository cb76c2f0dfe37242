// SPDX-License-Identifier: BSD-3-Clause
// The build facts every benchmark binary prints with its results, so that a
// figure quoted in docs/performance.md always carries its compiler and flags.
#pragma once

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#ifndef FINGERSMC_BENCH_CXX_FLAGS
#define FINGERSMC_BENCH_CXX_FLAGS "unknown"
#endif

namespace fingersmc::bench {

inline std::string compilerName() {
#if defined(__clang__)
  return "clang " __clang_version__;
#elif defined(__GNUC__)
  return "g++ " __VERSION__;
#else
  return "unknown";
#endif
}

/// Set by failBenchmark(): main() then exits non-zero, so that the ctest
/// smoke run of a benchmark that cannot do its work fails.
inline bool& anyBenchmarkFailed() {
  static bool failed = false;
  return failed;
}

/// Skips the benchmark with a message and marks the run as failed.
inline void failBenchmark(benchmark::State& st, const char* why) {
  anyBenchmarkFailed() = true;
  st.SkipWithError(why);
}

/// Adds compiler, flags and math-errno mode to the benchmark context block.
inline void addBuildContext() {
  benchmark::AddCustomContext("fingersmc_compiler", compilerName());
  benchmark::AddCustomContext("fingersmc_cxx_flags", FINGERSMC_BENCH_CXX_FLAGS);
#if defined(__NO_MATH_ERRNO__)
  benchmark::AddCustomContext("fingersmc_math_errno", "off (-fno-math-errno)");
#else
  benchmark::AddCustomContext("fingersmc_math_errno", "on (default)");
#endif
}

/// The peers as one context value, "Pinocchio 4.1.0, MuJoCo 2.2.2": Google
/// Benchmark keeps one value per key and refuses (with a message on every
/// run) a second AddCustomContext of a key, so the peers share one entry.
inline std::string peerList(const std::vector<std::string>& names) {
  std::string list;
  for (const std::string& name : names) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

/// Records the peers that passed the agreement check (the ones timed) under
/// the key "peers", once per run; nothing when none passed.
inline void addPeerContext(const std::vector<std::string>& names) {
  if (!names.empty()) benchmark::AddCustomContext("peers", peerList(names));
}

}  // namespace fingersmc::bench
