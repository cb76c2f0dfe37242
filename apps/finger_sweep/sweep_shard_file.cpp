// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_shard_file.hpp"

#include <charconv>

#include "crc32.hpp"
#include "sweep_identity.hpp"

namespace finger_sweep {
namespace {

constexpr const char* kMagic = "# finger_sweep-shard-1 ";

bool whole(const std::string& t, long& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return !t.empty() && r.ec == std::errc() && r.ptr == t.data() + t.size() && v >= 0;
}

/// "X<sep>Y" as two whole numbers.
bool pair(const std::string& t, const std::string& sep, long& a, long& b) {
  const std::size_t at = t.find(sep);
  return at != std::string::npos && whole(t.substr(0, at), a) && whole(t.substr(at + sep.size()), b);
}

}  // namespace

std::string shardProvenanceLine(const ShardProvenance& p) {
  return std::string(kMagic) + shardField(p.shard) + " range=" + std::to_string(p.span.first) + ".." +
         std::to_string(p.span.end() - 1) + " crc32=" + crc32Hex(p.crc32) + " " + p.identity + "\n";
}

bool parseShardProvenance(const std::string& line, ShardProvenance& out, std::string& problem) {
  const std::string magic(kMagic);
  if (line.compare(0, magic.size(), magic) != 0) {
    problem =
        "not a shard file (its first line is not '# finger_sweep-shard-1 ...'; shards are written by "
        "finger_sweep --shard K/N)";
    return false;
  }
  const std::string rest = line.substr(magic.size());
  long first = 0, last = 0;
  const std::string crc = identityField(rest, "crc32");
  if (!pair(identityField(rest, "shard"), "/", out.shard.index, out.shard.count) || out.shard.count < 1 ||
      out.shard.index >= out.shard.count || !pair(identityField(rest, "range"), "..", first, last) ||
      last < first || crc.size() != 8) {
    problem = "damaged provenance line (shard=K/N range=A..B crc32=C expected)";
    return false;
  }
  std::uint32_t c = 0;
  const auto r = std::from_chars(crc.data(), crc.data() + crc.size(), c, 16);
  if (r.ec != std::errc() || r.ptr != crc.data() + crc.size()) {
    problem = "damaged provenance line (crc32 is not 8 hex digits)";
    return false;
  }
  out.crc32 = c;
  out.span = RunSpan{first, last - first + 1};
  // The identity: every field after crc32=.
  const std::size_t at = rest.find(" ", rest.find("crc32="));
  out.identity = at == std::string::npos ? std::string() : rest.substr(at + 1);
  RunSpan whole_sweep;
  if (!sweepSpanOf(out.identity, whole_sweep)) {
    problem = "damaged provenance line (the sweep's first-run and runs are missing)";
    return false;
  }
  return true;
}

bool sweepSpanOf(const std::string& identity, RunSpan& out) {
  return whole(identityField(identity, "first-run"), out.first) &&
         whole(identityField(identity, "runs"), out.count);
}

}  // namespace finger_sweep
