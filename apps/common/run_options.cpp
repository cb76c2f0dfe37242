// SPDX-License-Identifier: BSD-3-Clause
#include "run_options.hpp"

namespace fingersmc::cli {

const ChoiceTable<sim::Integrator>& integratorChoices() {
  static const ChoiceTable<sim::Integrator> table = {{"cvode", sim::Integrator::cvode},
                                                     {"erk", sim::Integrator::erk}};
  return table;
}

const ChoiceTable<sim::FrictionModel>& frictionChoices() {
  static const ChoiceTable<sim::FrictionModel> table = {{"exact", sim::FrictionModel::exact},
                                                        {"tanh", sim::FrictionModel::tanh}};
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

Domain rtolDomain() {
  // PlantOptions::validate accepts [1e-15, 1); the sign is checked first so
  // that 0 and negative values get the plainer message.
  return Domain::interval(Domain::Sign::positive, 1e-15, 1.0, false);
}

}  // namespace fingersmc::cli
