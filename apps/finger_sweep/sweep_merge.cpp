// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_merge.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "crc32.hpp"
#include "sweep_csv.hpp"
#include "sweep_identity.hpp"
#include "sweep_options.hpp"
#include "sweep_shard_file.hpp"

namespace finger_sweep {
namespace {

struct ShardInput {
  std::string path;
  ShardProvenance p;
};

std::string runs(RunSpan s) { return std::to_string(s.first) + ".." + std::to_string(s.end() - 1); }

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("merge: " + path + ": cannot read: " + std::strerror(errno));
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

ShardInput readProvenance(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError("merge: " + path + ": cannot read: " + std::strerror(errno));
  ShardInput s{path, {}};
  std::string line, problem;
  std::getline(in, line);
  if (!parseShardProvenance(line, s.p, problem)) throw UsageError("merge: " + path + ": " + problem);
  return s;
}

/// " (shard K/N is missing)" when every file has the same N; else empty.
std::string missingShard(const std::vector<ShardInput>& in, RunSpan sweep, long run) {
  const long n = in.front().p.shard.count;
  for (const ShardInput& s : in) {
    if (s.p.shard.count != n) return "";
  }
  for (long k = 0; k < n; ++k) {
    if (shardSpan(sweep.first, sweep.count, k, n).first == run) {
      return " (shard " + std::to_string(k) + "/" + std::to_string(n) + " is missing)";
    }
  }
  return "";
}

/// Refuses files of other sweeps, slices that disagree with their K/N,
/// overlaps and gaps; sorts the files by their first run.
void checkTiling(std::vector<ShardInput>& in, RunSpan& sweep) {
  const ShardInput& first = in.front();
  sweepSpanOf(first.p.identity, sweep);
  for (const ShardInput& s : in) {
    const std::string diff =
        identityDifference(s.p.identity, first.p.identity, "in " + s.path, "in " + first.path);
    if (!diff.empty())
      throw UsageError("merge: " + s.path + " is of another sweep than " + first.path + ": " + diff);
    const RunSpan expect = shardSpan(sweep.first, sweep.count, s.p.shard.index, s.p.shard.count);
    if (s.p.shard.count > sweep.count || expect.first != s.p.span.first || expect.count != s.p.span.count) {
      throw UsageError("merge: " + s.path + ": damaged provenance line (runs " + runs(s.p.span) +
                       " are not slice " + std::to_string(s.p.shard.index) + "/" +
                       std::to_string(s.p.shard.count) + " of runs " + runs(sweep) + ")");
    }
  }
  std::stable_sort(in.begin(), in.end(),
                   [](const ShardInput& a, const ShardInput& b) { return a.p.span.first < b.p.span.first; });
  long next = sweep.first;
  for (std::size_t i = 0; i < in.size(); ++i) {
    const RunSpan s = in[i].p.span;
    if (s.first < next) {
      throw UsageError("merge: " + in[i - 1].path + " (runs " + runs(in[i - 1].p.span) + ") and " +
                       in[i].path + " (runs " + runs(s) + ") overlap");
    }
    if (s.first > next) {
      throw UsageError("merge: runs " + runs(RunSpan{next, s.first - next}) + " are in none of the files" +
                       missingShard(in, sweep, next));
    }
    next = s.end();
  }
  if (next < sweep.end()) {
    throw UsageError("merge: runs " + runs(RunSpan{next, sweep.end() - next}) + " are in none of the files" +
                     missingShard(in, sweep, next));
  }
}

/// The rows of one shard file (no CSV header), after checking its CRC-32,
/// its header and that its rows are its runs in order.
std::string shardRows(const ShardInput& s) {
  const std::string bytes = readAll(s.path);
  const std::size_t nl = bytes.find('\n');
  const std::string body = nl == std::string::npos ? std::string() : bytes.substr(nl + 1);
  if (crc32(body) != s.p.crc32) {
    throw UsageError("merge: " + s.path +
                     ": its rows do not match the CRC-32 of its first line (the file was "
                     "altered or cut)");
  }
  const std::string header = csvHeader() + "\n";
  if (body.compare(0, header.size(), header) != 0) {
    throw UsageError("merge: " + s.path + ":2: not finger_sweep's CSV header");
  }
  std::size_t pos = header.size();
  for (long run = s.p.span.first; run < s.p.span.end(); ++run) {
    const std::string prefix = std::to_string(run) + ",";
    const std::size_t end = body.find('\n', pos);
    if (end == std::string::npos || body.compare(pos, prefix.size(), prefix) != 0) {
      throw UsageError("merge: " + s.path + ":" + std::to_string(run - s.p.span.first + 3) +
                       ": expected run " + std::to_string(run));
    }
    pos = end + 1;
  }
  if (pos != body.size()) throw UsageError("merge: " + s.path + ": rows after the slice's last run");
  return body.substr(header.size());
}

const char* kMergeFooter = R"(
Each SHARD is a file written by finger_sweep --shard K/N (its first line
names the sweep and the slice). The files may be given in any order. The
merge refuses, with one line and exit status 2, a file that is not a shard
file or was altered or cut (CRC-32), files of another sweep (other flags,
another seed or version; the line names the flag), overlapping slices and
runs in none of the files (a missing shard). OUT is written to a temporary
file and renamed when complete: it is byte for byte the file a single
finger_sweep run of the whole sweep writes (no provenance line).

EXIT STATUS
  0 success, 2 bad input, 1 writing failed.
)";

}  // namespace

int runMerge(int argc, const char* const* argv) {
  CLI::App app{
      "finger_sweep merge: joins the files of the slices of one sweep (finger_sweep --shard K/N) into "
      "the file a single finger_sweep run writes.",
      "finger_sweep merge"};
  app.footer(kMergeFooter);
  std::string out_path;
  std::vector<std::string> paths;
  bool quiet = false;
  app.add_option("OUT", out_path, "The merged CSV to write")->required();
  app.add_option("SHARD", paths, "The shard files, one per slice, in any order")->required();
  app.add_flag("--quiet", quiet, "Print nothing on success");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app.help();
    return 0;
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    throw UsageError("merge: " + msg + " (see finger_sweep merge --help)");
  }
  AtomicOutputFile out;
  out.open(out_path, "merge: OUT");
  std::vector<ShardInput> in;
  for (const std::string& p : paths) in.push_back(readProvenance(p));
  RunSpan sweep;
  checkTiling(in, sweep);
  out.append(csvHeader() + "\n");
  for (const ShardInput& s : in) out.append(shardRows(s));
  out.commit();
  if (!quiet) {
    std::printf("finger_sweep merge: wrote %s: runs %s from %zu shard files\n", out_path.c_str(),
                runs(sweep).c_str(), in.size());
  }
  return 0;
}

}  // namespace finger_sweep
