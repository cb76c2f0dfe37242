// SPDX-License-Identifier: BSD-3-Clause
// The firmware's controller as the external controller of runScenario
// (host only): the options the firmware must run for its loop to be the
// simulator's own float loop, the float rounding of what the host sends,
// and the widening of what the firmware answers. finger_sim --pil and the
// test driver (tests/embedded/pil_loop.cpp) both close the loop with it.
#pragma once

#include <cstdint>
#include <functional>

#include "fingersmc/pil/pil_controller.hpp"
#include "fingersmc/sim/scenario.hpp"

namespace fingersmc::pil {

/// The SMC options runScenario gives its controller (the scenario's dt,
/// allocation and controller model, masses and inertias times
/// model_scale), cast to float as a float32 run casts them. Throws
/// std::invalid_argument when the scenario names another controller: the
/// firmware runs the paper's SMC only.
SlidingModeController<float>::Options effectiveSmcOptions(const sim::ScenarioOptions& o);

/// The handshake with the scenario's effective SMC options (run through
/// `interface`), then the scenario's reference and sample period: what
/// the firmware needs before firmwareController's first step.
PilIdentity configureFirmware(PilController& controller, const sim::ScenarioOptions& o,
                              PilInterface interface = PilInterface::cpp);

/// The firmware's answer widened to double, as the loop takes it.
sim::ExternalStep externalStepOf(const PilCommand& c);

/// Sees each sample's command (its step_ticks, for instance) before the
/// loop uses it.
using CommandObserver = std::function<void(long k, const PilCommand& command)>;

/// runScenario's external controller on `controller`, configured by
/// configureFirmware for the same scenario: the firmware's controller is
/// reset with the measured angles at sample 0, then steps once per sample
/// against its own evaluation of the reference (the host's, rounded to
/// float, to the bit). `controller` must outlive the
/// returned function. A link fault throws PilError naming the sample.
sim::ExternalController firmwareController(PilController& controller, CommandObserver observe = {});

/// Instructions per SysTick count under QEMU's mps2-an386 with -icount
/// shift=0: one instruction per virtual nanosecond, SysTick at the 25 MHz
/// processor clock (BOARD_CPU_CLOCK_HZ), so one count is 40 instructions.
inline constexpr std::uint32_t kQemuInstructionsPerTick = 40;

}  // namespace fingersmc::pil
