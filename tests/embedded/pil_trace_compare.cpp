// SPDX-License-Identifier: BSD-3-Clause
// Compares finger_sim's --pil trace with its host trace (--scalar float):
//
//   pil_trace_compare exact|tolerance HOST.csv PIL.csv
//
// exact: the --pil trace's header is the host's plus ",fw_step_cycles", and
// every row without that last column is byte-equal to the host's row.
// tolerance: u, forces, u_eq_hat, sigma, theta and omega within the bounds
// of pil_compare.hpp (docs/embedded.md, "Agreement in closed loop").
// Exit status: 0 agree, 1 they differ, 2 bad usage or an unreadable trace.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pil_compare.hpp"

namespace {

using fingersmc::pil::test::LoopRow;

const char* kCycleColumn = "fw_step_cycles";

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  if (lines.empty()) throw std::runtime_error(path + " is empty");
  return lines;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string cell; std::getline(ss, cell, ',');) out.push_back(cell);
  return out;
}

std::string withoutLastColumn(const std::string& line) { return line.substr(0, line.find_last_of(',')); }

int compareExact(const std::vector<std::string>& host, const std::vector<std::string>& pil) {
  if (pil[0] != host[0] + "," + kCycleColumn) {
    std::printf("pil_trace_compare: the --pil header is not the host's plus ,%s\n", kCycleColumn);
    return 1;
  }
  if (pil.size() != host.size()) {
    std::printf("pil_trace_compare: %zu --pil rows, %zu host rows\n", pil.size() - 1, host.size() - 1);
    return 1;
  }
  const std::vector<std::string> names = split(host[0]);
  for (std::size_t k = 1; k < host.size(); ++k) {
    if (withoutLastColumn(pil[k]) == host[k]) continue;
    const std::vector<std::string> a = split(pil[k]), b = split(host[k]);
    std::size_t i = 0;
    while (i < b.size() && i < a.size() && a[i] == b[i]) ++i;
    std::printf("pil_trace_compare: row %zu differs first in column %s: --pil %s, host %s\n", k - 1,
                i < names.size() ? names[i].c_str() : "?", i < a.size() ? a[i].c_str() : "(none)",
                i < b.size() ? b[i].c_str() : "(none)");
    return 1;
  }
  std::printf(
      "pil_trace_compare: the %zu common columns of the --pil trace are byte-equal to the host's over %zu "
      "rows\n",
      names.size(), host.size() - 1);
  return 0;
}

/// The rows as the comparison of pil_compare.hpp takes them.
std::vector<LoopRow> loopRows(const std::vector<std::string>& lines) {
  const std::vector<std::string> names = split(lines[0]);
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < names.size(); ++i) col[names[i]] = i;
  auto at = [&col](const std::vector<double>& v, const std::string& name) {
    const auto it = col.find(name);
    if (it == col.end()) throw std::runtime_error("no column " + name);
    return v.at(it->second);
  };
  std::vector<LoopRow> rows;
  for (std::size_t k = 1; k < lines.size(); ++k) {
    std::vector<double> v;
    for (const std::string& cell : split(lines[k])) v.push_back(std::strtod(cell.c_str(), nullptr));
    LoopRow r;
    for (int i = 0; i < 3; ++i) {
      const std::string j = std::to_string(i + 1);
      r.x.theta(i) = at(v, "theta_" + j);
      r.x.omega(i) = at(v, "omega_" + j);
      r.out.u(i) = at(v, "u_" + j);
      r.out.sigma(i) = at(v, "sigma_" + j);
      r.out.u_eq_hat(i) = at(v, "u_eq_hat_" + j);
      r.out.forces.flexor(i) = at(v, "F_flex_" + j);
      r.out.forces.extensor(i) = at(v, "F_ext_" + j);
    }
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc == 4 ? argv[1] : "";
  if (mode != "exact" && mode != "tolerance") {
    std::fprintf(stderr, "usage: pil_trace_compare exact|tolerance HOST.csv PIL.csv\n");
    return 2;
  }
  try {
    const std::vector<std::string> host = readLines(argv[2]), pil = readLines(argv[3]);
    if (mode == "exact") return compareExact(host, pil);
    return fingersmc::pil::test::compare("pil_trace_compare", loopRows(pil), loopRows(host), false,
                                         "finger_sim --scalar float")
               ? 0
               : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pil_trace_compare: %s\n", e.what());
    return 2;
  }
}
