// SPDX-License-Identifier: BSD-3-Clause
// finger_sim from Python: its option table, one run of its scenario from
// the same command line (parsed, checked and run by finger_sim's own
// library, apps/finger_sim/) and its trace file written by its TraceWriter,
// so that a Python run and its file are finger_sim's to the byte. The run
// releases the GIL.
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "bindings.hpp"
#include "cli_options.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "program_options.hpp"
#include "scenario_setup.hpp"
#include "trace_writer.hpp"

namespace fingersmc::py {

namespace {

namespace fs = finger_sim;

/// One finished run: the trace's rows and what the summary reports.
struct RunOutput {
  std::vector<fs::TraceRow> rows;
  sim::ScenarioResult result;
  sim::TrackingSummary tracking;
  fs::CliOptions cli;
  long reference_samples = 0;
  JointVector<double> fit_rms_residual_rad = JointVector<double>::Zero();
  double fault_from_s = 0;
};

/// finger_sim's run() without the file and the printed summary.
void runCommandLine(const std::vector<std::string>& args, RunOutput& out) {
  const Argv argv("finger_sim", args);
  if (fs::parseCommandLine(argv.argc(), argv.argv(), out.cli) != fs::ParseOutcome::run) {
    throw cli::UsageError("no run: the arguments asked for a help text");
  }
  const io::ReferenceData data = io::readReferenceCsv(out.cli.reference_path);
  const io::ReferenceFit fit = io::fitReference(data, out.cli.fit_order);
  const sim::ScenarioOptions options = fs::scenarioOf(out.cli, fit.polynomial);
  fs::checkScenario(options);
  out.reference_samples = static_cast<long>(data.t_s.size());
  out.fit_rms_residual_rad = fit.rms_residual_rad;
  out.fault_from_s = fs::faultFromSeconds(out.cli);
  sim::TrackingAccumulator tracking(out.fault_from_s);
  out.result = sim::runScenario(options, [&](const sim::TraceRow& row) {
    out.rows.push_back(fs::traceRowOf(row));
    tracking.add(row);
  });
  out.tracking = tracking.summary();
}

nb::object vector3(const JointVector<double>& v) {
  double* p = new double[3]{v(0), v(1), v(2)};
  nb::capsule owner(p, [](void* q) noexcept { delete[] static_cast<double*>(q); });
  return nb::cast(nb::ndarray<nb::numpy, double, nb::ndim<1>>(p, {3}, owner));
}

nb::dict solverDict(const sim::SolverStats& s) {
  nb::dict d;
  d["samples"] = s.samples;
  d["steps"] = s.steps;
  d["rhs_evals"] = s.rhs_evals;
  d["error_test_failures"] = s.error_test_failures;
  d["nonlinear_failures"] = s.nonlinear_failures;
  d["jacobian_evals"] = s.jacobian_evals;
  d["root_events"] = s.root_events;
  d["stick_events"] = s.stick_events;
  d["slip_events"] = s.slip_events;
  d["restarts"] = s.restarts;
  d["max_steps_in_sample"] = s.max_steps_in_sample;
  d["adaptive_segments"] = s.adaptive_segments;
  return d;
}

nb::dict summaryDict(const RunOutput& r) {
  const sim::TrackingSummary& t = r.tracking;
  nb::dict d;
  d["max_error_deg"] = vector3(t.max_error_deg);
  d["rms_error_deg"] = vector3(t.rms_error_deg);
  d["max_error_after_fault_deg"] = vector3(t.max_error_after_fault_deg);
  d["rms_error_after_fault_deg"] = vector3(t.rms_error_after_fault_deg);
  d["peak_flexor_N"] = vector3(t.peak_flexor_N);
  d["peak_extensor_N"] = vector3(t.peak_extensor_N);
  d["rows_after_fault"] = t.rows_after_fault;
  d["fault_from_s"] = r.fault_from_s;
  d["controller_faults"] = r.result.controller_faults;
  d["clipped_samples"] = r.result.clipped_samples;
  d["simulated_time_s"] = r.result.simulated_time_s;
  d["wall_time_s"] = r.result.wall_time_s;
  d["reference_path"] = r.cli.reference_path;
  d["reference_samples"] = r.reference_samples;
  d["fit_rms_residual_rad"] = vector3(r.fit_rms_residual_rad);
  return d;
}

/// The rows as an (N, 28) float64 array owning them.
nb::object rowsArray(std::vector<fs::TraceRow>&& rows) {
  auto* held = new std::vector<fs::TraceRow>(std::move(rows));
  nb::capsule owner(held, [](void* p) noexcept { delete static_cast<std::vector<fs::TraceRow>*>(p); });
  const std::size_t shape[2] = {held->size(), static_cast<std::size_t>(fs::kTraceColumns)};
  double* data = held->empty() ? nullptr : held->front().data();
  return nb::cast(nb::ndarray<nb::numpy, double, nb::ndim<2>>(data, 2, shape, owner));
}

nb::dict runScenarioArgs(const std::vector<std::string>& args) {
  auto out = std::make_unique<RunOutput>();
  translated([&] {
    nb::gil_scoped_release release;
    runCommandLine(args, *out);
  });
  nb::dict d = summaryDict(*out);
  nb::dict result;
  result["summary"] = d;
  result["solver"] = solverDict(out->result.stats);
  result["rows"] = rowsArray(std::move(out->rows));
  return result;
}

using RowsIn = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;

void writeTrace(const std::string& path, const RowsIn& rows) {
  if (rows.shape(1) != static_cast<std::size_t>(fs::kTraceColumns)) {
    throw nb::value_error(("rows: expected " + std::to_string(fs::kTraceColumns) + " columns").c_str());
  }
  translated([&] {
    nb::gil_scoped_release release;
    fs::TraceWriter writer(path, "path");
    fs::TraceRow row{};
    for (std::size_t i = 0; i < rows.shape(0); ++i) {
      for (std::size_t j = 0; j < row.size(); ++j) row[j] = rows(i, j);
      writer.write(row);
    }
    writer.commit();
  });
}

}  // namespace

void bindScenario(nb::module_& m) {
  bindSimulationError(m);
  m.attr("TRACE_HEADER") = fs::kTraceHeader;
  m.def(
      "sim_option_infos", [] { return optionInfoList(fs::simOptionInfos()); },
      "finger_sim's options (its option table, in --help's order), each a dict: key (the flag without "
      "'--'), metavar, group, summary, unit, domain, detail, default, note, switch, is_path, choices, "
      "controllers, integrators. fingersmc.run_scenario takes them as keywords.");
  m.def("run_scenario_args", &runScenarioArgs, "args"_a,
        "Runs finger_sim's scenario from its command-line arguments (\"--key=value\" or \"--key\"; "
        "fingersmc.run_scenario builds them) without writing a file: parsed, checked and run by "
        "finger_sim's code with the GIL released. Returns a dict: rows (an (N, 28) float64 array, the "
        "columns of TRACE_HEADER), summary (tracking errors [deg], peak tendon forces [N], ...) and "
        "solver (the integrator's counters). Bad input raises ValueError with finger_sim's one-line "
        "message ('--dt: ...'); a failed or diverged run raises SimulationError.");
  m.def("write_trace", &writeTrace, "path"_a, "rows"_a,
        "Writes rows (N, 28) as finger_sim's trace CSV (its TraceWriter: header, shortest round-trip "
        "numbers, a temporary file renamed when complete). Raises OSError when the file cannot be "
        "written.");
}

}  // namespace fingersmc::py
