// SPDX-License-Identifier: BSD-3-Clause
// Which sweep a journal or a shard file belongs to: one line of key=value
// fields naming every input that changes the rows (the version, the seed,
// the run range, each scenario and range flag, the bounds and the
// reference's bytes), so that a resume or a merge can refuse rows of
// another sweep and say which flag differs. --threads, --out, --quiet and
// --resume change no row and are left out.
#pragma once

#include <cstdint>
#include <string>

#include "sweep_options.hpp"

namespace finger_sweep {

/// The identity fields of a sweep, space-separated, in a fixed order,
/// numbers in shortest round-trip form: "version=... seed=... first-run=...
/// runs=... duration=... ... reference=BYTES:CRC32". Reads the reference
/// file (its bytes define the fitted reference). Throws UsageError naming
/// --reference when it cannot be read.
std::string sweepIdentity(const SweepOptions& options);

/// "shard=K/N", or "shard=-" without --shard.
std::string shardField(const Shard& shard);

/// The first field that differs between two identity lines, as a phrase
/// "--seed is '7' THERE, '8' HERE" (THERE names `theirs`, HERE `ours`);
/// empty when they agree.
std::string identityDifference(const std::string& theirs, const std::string& ours,
                               const std::string& there = "there", const std::string& here = "here");

/// The value of field `key` in an identity line; empty when absent.
std::string identityField(const std::string& line, const std::string& key);

}  // namespace finger_sweep
