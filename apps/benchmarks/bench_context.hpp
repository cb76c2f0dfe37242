// SPDX-License-Identifier: BSD-3-Clause
// The build facts every benchmark binary prints with its results, so that a
// figure quoted in docs/performance.md always carries its compiler and flags.
#pragma once

#include <benchmark/benchmark.h>

#include <string>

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

}  // namespace fingersmc::bench
