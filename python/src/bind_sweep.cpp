// SPDX-License-Identifier: BSD-3-Clause
// finger_sweep from Python: its option table, its header, and the CSV rows
// of any run range [first, first + count) of a sweep, parsed, checked, run
// and formatted by finger_sweep's own library (apps/finger_sweep/). Each
// run depends only on (seed, run index), so rows computed in chunks
// anywhere (threads, Dask workers) and put in run order are the file
// finger_sweep writes.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "program_options.hpp"
#include "sweep_csv.hpp"
#include "sweep_options.hpp"
#include "sweep_runner.hpp"
#include "sweep_validation.hpp"

namespace fingersmc::py {

namespace {

namespace fw = finger_sweep;

/// The sweep of the arguments, checked as finger_sweep checks it.
fw::SweepOptions parsedSweep(const std::vector<std::string>& args, PolynomialReference<double>& reference) {
  const Argv argv("finger_sweep", args);
  fw::SweepOptions options;
  if (fw::parseCommandLine(argv.argc(), argv.argv(), options) != fw::ParseOutcome::run) {
    throw cli::UsageError("no sweep: the arguments asked for a help text");
  }
  reference = io::fitReference(io::readReferenceCsv(options.reference_path)).polynomial;
  fw::validateScenarios(options, reference);
  return options;
}

std::vector<std::string> sweepRows(const std::vector<std::string>& args, long first, long count,
                                   int threads) {
  std::vector<std::string> rows;
  translated([&] {
    nb::gil_scoped_release release;
    PolynomialReference<double> reference;
    fw::SweepOptions options = parsedSweep(args, reference);
    const long end = options.first_run + options.runs;
    if (count < 0 || first < options.first_run || first > end - count) {
      throw cli::UsageError("runs [" + std::to_string(first) + ", " + std::to_string(first + count) +
                            ") are not in the sweep's runs [" + std::to_string(options.first_run) + ", " +
                            std::to_string(end) + ")");
    }
    options.first_run = first;
    options.runs = count;
    if (threads > 0) options.threads = threads;
    for (const fw::SweepRow& row : fw::runSweep(options, reference)) {
      rows.push_back(fw::csvRow(row, options.controller));
    }
  });
  return rows;
}

/// Parses and checks a sweep without running it: (first_run, runs, threads).
nb::tuple checkSweep(const std::vector<std::string>& args) {
  fw::SweepOptions options;
  translated([&] {
    nb::gil_scoped_release release;
    PolynomialReference<double> reference;
    options = parsedSweep(args, reference);
  });
  return nb::make_tuple(options.first_run, options.runs, options.threads);
}

}  // namespace

void bindSweep(nb::module_& m) {
  m.attr("SWEEP_HEADER") = fw::csvHeader();
  m.def(
      "sweep_option_infos", [] { return optionInfoList(fw::sweepOptionInfos()); },
      "finger_sweep's options (its option table, in --help's order), each a dict as sim_option_infos "
      "gives. fingersmc.sweep takes them as keywords.");
  m.def("check_sweep", &checkSweep, "args"_a,
        "Parses and checks a sweep's command-line arguments as finger_sweep does (options, reference, "
        "the scenarios at the ranges' corners) without running it; returns (first_run, runs, threads). "
        "Bad input raises ValueError with finger_sweep's one-line message.");
  m.def("sweep_rows", &sweepRows, "args"_a, "first"_a, "count"_a, "threads"_a = 0,
        "The CSV rows (no newline) of the sweep's runs first .. first + count - 1, formatted as "
        "finger_sweep writes them, computed on `threads` C++ threads (0: the sweep's --threads) with "
        "the GIL released. The runs must lie in the sweep's [first_run, first_run + runs). Bad input "
        "raises ValueError with finger_sweep's one-line message; a run that fails is its row's status.");
}

}  // namespace fingersmc::py
