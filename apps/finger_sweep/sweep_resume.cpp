// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_resume.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_text.hpp"
#include "random_draws.hpp"
#include "sweep_csv.hpp"
#include "sweep_identity.hpp"
#include "sweep_shard_file.hpp"

namespace finger_sweep {
namespace {

namespace fs = std::filesystem;

void note(const std::string& what) {
  std::fprintf(stderr, "finger_sweep: %s\n", fingersmc::cli::printableLine(what).c_str());
}

/// Why `path` is not the complete file of this sweep; empty when it is.
std::string finishedFileProblem(const SweepOptions& o, const std::string& header, RunSpan span) {
  std::ifstream in(o.out_path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line)) return "it is empty or unreadable";
  if (o.shard.active()) {
    ShardProvenance p;
    std::string problem;
    if (!parseShardProvenance(line, p, problem)) return problem;
    const std::string diff =
        identityDifference(p.identity + " " + shardField(p.shard), header, "in the file", "here");
    if (!diff.empty()) return "it is of another sweep: " + diff;
    if (!std::getline(in, line)) return "it has no CSV header";
  }
  if (line != csvHeader()) return "its CSV header is not finger_sweep's";
  long rows = 0;
  std::string first_row;
  while (std::getline(in, line)) {
    if (rows == 0) first_row = line;
    ++rows;
  }
  if (rows != span.count) {
    return "it holds " + std::to_string(rows) + " rows, the sweep " + std::to_string(span.count);
  }
  const std::string expected = std::to_string(span.first) + "," +
                               std::to_string(runSeed(o.seed, static_cast<std::uint64_t>(span.first))) + "," +
                               fingersmc::sim::controllerName(o.controller) + ",";
  if (first_row.compare(0, expected.size(), expected) != 0) {
    return "its first row is not run " + std::to_string(span.first) + " of --seed " + std::to_string(o.seed) +
           " with --controller " + fingersmc::sim::controllerName(o.controller);
  }
  return "";
}

}  // namespace

SweepStart startSweep(const SweepOptions& options, const std::string& header, RunSpan span,
                      JournalWriter& journal) {
  const std::string path = journalPath(options.out_path);
  std::error_code ec;
  SweepStart start;
  if (options.resume && fs::exists(path, ec)) {
    start.done = journal.resume(path, header, span);
    AtomicOutputFile::removeStale(options.out_path);
    return start;
  }
  if (options.resume && fs::exists(options.out_path, ec)) {
    const std::string problem = finishedFileProblem(options, header, span);
    if (!problem.empty()) {
      throw UsageError("--resume: no journal " + path + ", and '" + options.out_path +
                       "' is not this sweep's complete file: " + problem);
    }
    note("--resume: '" + options.out_path + "' is complete (no journal " + path + "): nothing to do");
    start.nothing_to_do = true;
    return start;
  }
  journal.create(path, header);
  if (options.resume) note("--resume: no journal " + path + ": the sweep starts from its first run");
  return start;
}

}  // namespace finger_sweep
