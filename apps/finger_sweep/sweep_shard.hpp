// SPDX-License-Identifier: BSD-3-Clause
// Slices of a sweep for batch schedulers (--shard K/N): contiguous run
// ranges in run order, so that joining the slices' files in order gives the
// one-machine file, and equal to within one run, so that no job of an array
// waits on a larger one.
#pragma once

namespace finger_sweep {

/// --shard K/N: this process runs slice `index` of `count` (count 0: no
/// --shard, the whole sweep).
struct Shard {
  long index = 0;
  long count = 0;
  bool active() const noexcept { return count > 0; }
};

/// Runs first .. first + count - 1.
struct RunSpan {
  long first = 0;
  long count = 0;
  long end() const noexcept { return first + count; }  ///< one past the last run
};

/// Slice k of n (0 <= k < n <= runs) of runs first .. first + runs - 1:
/// slice k starts at floor(k runs / n), so slices differ in size by at most
/// one and tile the sweep without gaps. runs * n must fit a long (runs and n
/// are at most 10^7).
inline RunSpan shardSpan(long first, long runs, long k, long n) noexcept {
  const long begin = runs * k / n;
  const long end = runs * (k + 1) / n;
  return RunSpan{first + begin, end - begin};
}

/// The runs a process with these options computes: its slice, or all.
inline RunSpan runsOfProcess(long first, long runs, const Shard& shard) noexcept {
  return shard.active() ? shardSpan(first, runs, shard.index, shard.count) : RunSpan{first, runs};
}

}  // namespace finger_sweep
