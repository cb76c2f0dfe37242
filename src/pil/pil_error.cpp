// SPDX-License-Identifier: BSD-3-Clause
#include "fingersmc/pil/pil_error.hpp"

namespace fingersmc::pil {

const char* toString(PilFault f) noexcept {
  switch (f) {
    case PilFault::timeout:
      return "timeout";
    case PilFault::crc:
      return "crc";
    case PilFault::lost_byte:
      return "lost-byte";
    case PilFault::framing:
      return "framing";
    case PilFault::sequence:
      return "sequence";
    case PilFault::firmware_reset:
      return "firmware-reset";
    case PilFault::firmware_error:
      return "firmware-error";
    case PilFault::protocol:
      return "protocol";
    case PilFault::qemu_missing:
      return "qemu-missing";
    case PilFault::target_exited:
      return "target-exited";
    case PilFault::io:
      return "io";
  }
  return "unknown";
}

namespace {
std::string compose(long sample, const std::string& detail) {
  return "pil: " + detail +
         (sample >= 0 ? " at sample " + std::to_string(sample) : std::string(" during set-up"));
}
}  // namespace

PilError::PilError(PilFault fault, long sample, const std::string& detail)
    : std::runtime_error(compose(sample, detail)), fault_(fault), sample_(sample), detail_(detail) {}

}  // namespace fingersmc::pil
