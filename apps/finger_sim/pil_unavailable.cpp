// SPDX-License-Identifier: BSD-3-Clause
// finger_sim without the processor-in-the-loop link (fingersmc::pil is
// built on POSIX hosts only): --pil is refused with one line.
#include <stdexcept>

#include "pil_run.hpp"

namespace finger_sim {

bool pilAvailable() noexcept { return false; }

void preparePil(CliOptions&) {
  throw UsageError(
      "--pil: this finger_sim is built without the processor-in-the-loop link (fingersmc::pil, "
      "POSIX hosts only)");
}

fingersmc::sim::ScenarioResult runPil(const CliOptions&, const fingersmc::sim::ScenarioOptions&,
                                      const PilRowSink&, PilFacts&) {
  throw std::logic_error("runPil without the link");
}

std::optional<std::pair<int, std::string>> classifyPilFailure(const std::exception&) { return std::nullopt; }

}  // namespace finger_sim
