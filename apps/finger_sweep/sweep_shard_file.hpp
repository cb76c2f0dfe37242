// SPDX-License-Identifier: BSD-3-Clause
// The file of one --shard slice: the one-machine file's header and rows for
// the slice's runs, after one provenance line
//
//   # finger_sweep-shard-1 shard=K/N range=A..B crc32=C IDENTITY
//
// naming the slice (runs A..B), the CRC-32 of everything after the line, and the
// sweep's identity (sweep_identity.hpp), so that `finger_sweep merge` can
// check that the files are of one sweep, whole, and tile it. A provenance
// line in the file itself (not a sidecar) travels with the rows through any
// copy; the one-machine file has none and stays as before.
#pragma once

#include <cstdint>
#include <string>

#include "sweep_shard.hpp"

namespace finger_sweep {

/// What a shard file's first line says.
struct ShardProvenance {
  Shard shard{};
  RunSpan span{};           ///< the slice's runs
  std::uint32_t crc32 = 0;  ///< of the bytes after the line
  std::string identity;     ///< the sweep's identity fields
};

/// The provenance line, with its newline.
std::string shardProvenanceLine(const ShardProvenance& p);

/// Parses a first line (no newline). False with the reason when it is not
/// a provenance line.
bool parseShardProvenance(const std::string& line, ShardProvenance& out, std::string& problem);

/// The run range a sweep's identity names (first-run, runs); false when the
/// fields are missing.
bool sweepSpanOf(const std::string& identity, RunSpan& out);

}  // namespace finger_sweep
