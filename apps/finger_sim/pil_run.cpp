// SPDX-License-Identifier: BSD-3-Clause
#include "pil_run.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <vector>

#include "fingersmc/pil/link.hpp"
#include "fingersmc/pil/scenario_link.hpp"

#ifndef FINGERSMC_PIL_DEFAULT_IMAGE
#define FINGERSMC_PIL_DEFAULT_IMAGE ""
#endif

namespace finger_sim {
namespace {

namespace pil = fingersmc::pil;
namespace sim = fingersmc::sim;

bool isFile(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string baseName(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

/// The link the options name; QEMU is ended when it is destroyed.
std::unique_ptr<pil::Target> openTarget(const CliOptions& c) {
  if (c.pil == PilTarget::qemu) {
    pil::QemuOptions q;
    q.image = c.pil_image;
    return std::make_unique<pil::QemuTarget>(q);
  }
  try {
    return std::make_unique<pil::SerialTarget>(c.pil_serial_path, c.baud);
  } catch (const std::invalid_argument& e) {  // a rate termios does not know
    throw UsageError(std::string("--baud: ") + e.what());
  }
}

std::chrono::milliseconds timeoutOf(const CliOptions& c) {
  // At least 1 ms; a day at most (a larger value waits as long as forever).
  const double ms = std::min(std::ceil(c.pil_timeout_s * 1e3), 86400e3);
  return std::chrono::milliseconds(std::max(1LL, static_cast<long long>(ms)));
}

}  // namespace

bool pilAvailable() noexcept { return true; }

void preparePil(CliOptions& c) {
  if (c.pil != PilTarget::qemu) return;
  if (c.pil_image.empty()) {
    const std::string built = FINGERSMC_PIL_DEFAULT_IMAGE;
    if (built.empty() || !isFile(built)) {
      throw UsageError("--pil-image: not given, and the build tree has no " +
                       (built.empty() ? std::string("firmware") : built) +
                       " (ctest -R pil_cross_build builds it)");
    }
    c.pil_image = built;
  } else if (!isFile(c.pil_image)) {
    throw UsageError("--pil-image: " + c.pil_image + " is not a file");
  }
}

sim::ScenarioResult runPil(const CliOptions& c, const sim::ScenarioOptions& o, const PilRowSink& sink,
                           PilFacts& facts) {
  const std::unique_ptr<pil::Target> target = openTarget(c);
  facts.target =
      c.pil == PilTarget::qemu ? "QEMU mps2-an386 running " + baseName(c.pil_image) : target->describe();
  // SysTick counts processor clocks; under QEMU's -icount shift=0 the
  // processor clock is QEMU's 25 MHz and one count is 40 instructions.
  facts.instructions = c.pil == PilTarget::qemu;
  const double cycles_per_tick = facts.instructions ? pil::kQemuInstructionsPerTick : 1.0;

  pil::PilController controller(*target, timeoutOf(c));
  facts.build_id = pil::configureFirmware(controller, o).build_id;

  std::vector<double> cycles;
  cycles.reserve(static_cast<std::size_t>(sim::sampleCount(o)) + 1u);
  const sim::ExternalController external = pil::firmwareController(
      controller,
      [&](long, const pil::PilCommand& command) { cycles.push_back(command.step_ticks * cycles_per_tick); });
  std::size_t row = 0;
  double sum = 0;
  const sim::ScenarioResult result = sim::runScenario(
      o,
      [&](const sim::TraceRow& r) {
        const double step = cycles.at(row++);
        sum += step;
        facts.max_cycles = std::max(facts.max_cycles, step);
        sink(r, step);
      },
      external);
  facts.samples = static_cast<long>(row);
  facts.mean_cycles = row > 0 ? sum / static_cast<double>(row) : 0.0;
  return result;
}

std::optional<std::pair<int, std::string>> classifyPilFailure(const std::exception& e) {
  const auto* fault = dynamic_cast<const pil::PilError*>(&e);
  if (fault == nullptr) return std::nullopt;
  // A firmware of another protocol, scalar type or controller options is
  // the wrong firmware for the options given: bad input.
  const bool wrong_firmware = fault->fault() == pil::PilFault::protocol && fault->sample() == pil::kNoSample;
  return {{wrong_firmware ? 2 : 1, e.what()}};
}

}  // namespace finger_sim
