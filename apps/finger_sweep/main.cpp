// SPDX-License-Identifier: BSD-3-Clause
// finger_sweep: Monte Carlo robustness sweep. Draws N scenarios from the
// given ranges by a seed, runs them over threads and writes one CSV summary
// row per run; journals each finished run so that an interrupted sweep
// continues with --resume; runs one slice with --shard K/N, and joins the
// slices with the merge subcommand. Every error is caught here: exit 0 on
// success, 2 for bad input (one line naming the flag or file:line:field),
// 1 when writing fails, 128 + the signal when SIGINT or SIGTERM stopped it.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "cli_text.hpp"
#include "crc32.hpp"
#include "exit_status.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/simulation_error.hpp"
#include "sweep_csv.hpp"
#include "sweep_identity.hpp"
#include "sweep_interrupt.hpp"
#include "sweep_journal.hpp"
#include "sweep_merge.hpp"
#include "sweep_options.hpp"
#include "sweep_resume.hpp"
#include "sweep_runner.hpp"
#include "sweep_shard_file.hpp"
#include "sweep_validation.hpp"

namespace {

namespace sim = fingersmc::sim;
using finger_sweep::RowDigest;
using finger_sweep::RunSpan;
using finger_sweep::SweepOptions;
using finger_sweep::SweepRow;
using finger_sweep::UsageError;

void printProgress(long done, long total, double elapsed_s) {
  const double left =
      done > 0 ? elapsed_s * static_cast<double>(total - done) / static_cast<double>(done) : 0.0;
  std::fprintf(stderr, "\rfinger_sweep: %ld/%ld runs, %.0f s, about %.0f s left   ", done, total, elapsed_s,
               left);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

void printSummary(std::FILE* to, const SweepOptions& o, const std::vector<RowDigest>& rows, long computed,
                  double wall_s) {
  long within = 0, failed = 0;
  std::vector<double> max_err[fingersmc::kJoints];
  for (const RowDigest& r : rows) {
    within += r.within_bounds ? 1 : 0;
    if (!r.ok) {
      ++failed;
      continue;
    }
    for (int i = 0; i < fingersmc::kJoints; ++i) max_err[i].push_back(r.max_error_deg(i));
  }
  const double n = static_cast<double>(rows.size());
  std::fprintf(to, "finger_sweep: %zu runs of %s (%s, %d threads) in %.2f s (%.1f runs/s)\n", rows.size(),
               sim::controllerName(o.controller), finger_sweep::integratorName(o.integrator), o.threads,
               wall_s, static_cast<double>(computed) / wall_s);
  if (computed != static_cast<long>(rows.size())) {
    std::fprintf(to, "  resumed: %ld runs from the journal, %ld run now\n",
                 static_cast<long>(rows.size()) - computed, computed);
  }
  std::fprintf(to, "  within the bounds (%g, %g, %g deg): %ld of %zu (%.1f %%); runs that failed: %ld\n",
               o.bounds_deg(0), o.bounds_deg(1), o.bounds_deg(2), within, rows.size(),
               100.0 * static_cast<double>(within) / n, failed);
  const char* names[] = {"MCP", "PIP", "DIP"};
  for (int i = 0; i < fingersmc::kJoints; ++i) {
    std::vector<double>& v = max_err[i];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    auto q = [&v](double p) {
      return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5)];
    };
    std::fprintf(to, "  %s max error [deg]: median %.4g, 95th percentile %.4g, worst %.4g\n", names[i],
                 q(0.5), q(0.95), v.back());
  }
  std::fprintf(to, "  wrote %s\n", o.out_path.c_str());
}

/// The rows of a sweep's runs as CSV text (indexed from span.first), with
/// their digests: those the journal held, then those run now.
struct SweepRows {
  std::vector<std::string> text;
  std::vector<RowDigest> digest;
};

/// Takes over the journaled rows; returns which runs are done.
std::vector<bool> adoptJournaled(std::vector<finger_sweep::JournalRecord>& done, RunSpan span,
                                 const std::string& journal, SweepRows& rows) {
  std::vector<bool> skip(static_cast<std::size_t>(span.count), false);
  for (finger_sweep::JournalRecord& r : done) {
    const auto i = static_cast<std::size_t>(r.run - span.first);
    if (!finger_sweep::digestCsvRow(r.row, rows.digest[i])) {
      throw UsageError(journal + ": run " + std::to_string(r.run) +
                       ": the row has not the columns of this finger_sweep");
    }
    rows.text[i] = std::move(r.row);
    skip[i] = true;
  }
  done.clear();
  return skip;
}

/// The file: for a shard its provenance line, then the header and rows.
void writeFile(const SweepOptions& o, const std::string& identity, RunSpan span, SweepRows& rows,
               finger_sweep::AtomicOutputFile& out) {
  std::string body = finger_sweep::csvHeader() + "\n";
  body.reserve(body.size() + rows.text.size() * 700);
  for (std::string& r : rows.text) {
    body += r;
    body += '\n';
    std::string().swap(r);
  }
  if (o.shard.active()) {
    out.append(finger_sweep::shardProvenanceLine({o.shard, span, finger_sweep::crc32(body), identity}));
  }
  out.commit(body);
}

/// The end of a sweep that a signal stopped: the journal synced and named.
int reportStop(bool journaling, bool show_progress, finger_sweep::JournalWriter& journal, RunSpan span) {
  const int sig = finger_sweep::StopOnSignal::signal();
  if (!journaling) {
    std::fprintf(stderr, "%sfinger_sweep: stopped by %s\n", show_progress ? "\n" : "",
                 finger_sweep::signalName(sig));
    return 128 + sig;
  }
  journal.close();
  std::fprintf(stderr,
               "%sfinger_sweep: stopped by %s: %ld of %ld runs kept in %s; the same command with "
               "--resume continues the sweep\n",
               show_progress ? "\n" : "", finger_sweep::signalName(sig), journal.records(), span.count,
               journal.path().c_str());
  return 128 + sig;
}

int run(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "merge") == 0) return finger_sweep::runMerge(argc - 1, argv + 1);
  SweepOptions options;
  if (finger_sweep::parseCommandLine(argc, argv, options) == finger_sweep::ParseOutcome::exit_success)
    return 0;
  // The destination first: an unwritable --out is found before any work.
  finger_sweep::AtomicOutputFile out;
  out.open(options.out_path);
  // From here until the runs end a signal is a request to stop (exit 128 +
  // the signal, the journal kept), also while the sweep is being set up.
  std::optional<finger_sweep::StopOnSignal> stop_on_signal(std::in_place);
  // Standard output keeps no journal (there is no file to resume).
  const bool journaling = !out.toStandardOutput();
  const fingersmc::io::ReferenceData data = fingersmc::io::readReferenceCsv(options.reference_path);
  const fingersmc::PolynomialReference<double> reference = fingersmc::io::fitReference(data).polynomial;
  finger_sweep::validateScenarios(options, reference);

  // Interruption and shards: the journal, the runs it holds, the slice.
  const RunSpan span = finger_sweep::runsOfProcess(options.first_run, options.runs, options.shard);
  const std::string identity = finger_sweep::sweepIdentity(options);
  finger_sweep::JournalWriter journal;
  finger_sweep::SweepStart start;
  if (journaling) {
    start = finger_sweep::startSweep(options, identity + " " + finger_sweep::shardField(options.shard), span,
                                     journal);
  }
  if (start.nothing_to_do) return 0;
  SweepRows rows{std::vector<std::string>(static_cast<std::size_t>(span.count)),
                 std::vector<RowDigest>(static_cast<std::size_t>(span.count))};
  finger_sweep::SweepHooks hooks;
  hooks.skip = adoptJournaled(start.done, span, journal.path(), rows);
  const long journaled = journal.records();
  std::atomic<bool> failed{false};
  std::string failure;
  hooks.on_row = [&](SweepRow&& row) {
    try {
      const auto i = static_cast<std::size_t>(row.run - span.first);
      rows.text[i] = finger_sweep::csvRow(row, options.controller);
      finger_sweep::digestCsvRow(rows.text[i], rows.digest[i]);
      if (!journaling || journal.append(row.run, rows.text[i])) return;
      if (!failed.exchange(true))
        failure = "cannot write the journal " + journal.path() + ": " + journal.errorText();
    } catch (const std::exception& e) {
      if (!failed.exchange(true)) failure = e.what();
    }
    finger_sweep::StopOnSignal::request();
  };

  const bool show_progress = ::isatty(STDERR_FILENO) == 1;
  const auto t0 = std::chrono::steady_clock::now();
  {
    hooks.stop = &finger_sweep::StopOnSignal::flag();
    SweepOptions slice = options;
    slice.first_run = span.first;
    slice.runs = span.count;
    finger_sweep::runSweep(slice, reference,
                           show_progress ? finger_sweep::ProgressFn(printProgress) : nullptr, hooks);
  }
  stop_on_signal.reset();
  const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - t0;
  if (failed) throw std::runtime_error(failure);
  if (finger_sweep::StopOnSignal::flag().load()) return reportStop(journaling, show_progress, journal, span);
  writeFile(options, identity, span, rows, out);
  if (journaling) journal.remove();
  // With the CSV on standard output the summary goes to stderr.
  if (!options.quiet) {
    printSummary(out.toStandardOutput() ? stderr : stdout, options, rows.digest, span.count - journaled,
                 wall.count());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return fingersmc::cli::exitStatus("finger_sweep", [&] { return run(argc, argv); });
}
