// SPDX-License-Identifier: BSD-3-Clause
#include "run_options.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace fingersmc::cli {

namespace {

template <class Enum, std::size_t N>
ChoiceTable<Enum> tableOf(const std::array<sim::NamedValue<Enum>, N>& names) {
  ChoiceTable<Enum> table;
  for (const sim::NamedValue<Enum>& e : names) table.push_back({e.name, e.value});
  return table;
}

}  // namespace

const ChoiceTable<sim::Integrator>& integratorChoices() {
  static const ChoiceTable<sim::Integrator> table = [] {
    ChoiceTable<sim::Integrator> t = tableOf(sim::kIntegratorNames);
    t.erase(std::remove_if(t.begin(), t.end(),
                           [](const auto& c) { return c.second == sim::Integrator::rk_fixed; }),
            t.end());
    return t;
  }();
  return table;
}

const ChoiceTable<sim::FrictionModel>& frictionChoices() {
  static const ChoiceTable<sim::FrictionModel> table = tableOf(sim::kFrictionModelNames);
  return table;
}

void refuseFaultConflict(const RawValues& level) {
  const auto nf = level.find("no-fault");
  if (nf == level.end() || !parseBool(nf->second)) return;
  for (const char* other : {"fault-mu", "fault-time"}) {
    const auto it = level.find(other);
    if (it != level.end()) {
      fail(nf->second.source, std::string("conflicts with ") + (it->second.source.file.empty() ? "--" : "") +
                                  other + " (give one of them)");
    }
  }
}

std::string maxAngleText(double max_abs_angle_rad) {
  return std::isinf(max_abs_angle_rad) ? std::string("none") : compactNumber(max_abs_angle_rad);
}

Domain rtolDomain() {
  // PlantOptions::validate accepts [1e-15, 1); the sign is checked first so
  // that 0 and negative values get the plainer message.
  return Domain::interval(Domain::Sign::positive, 1e-15, 1.0, false);
}

}  // namespace fingersmc::cli
