// SPDX-License-Identifier: BSD-3-Clause
// A fault-injecting relay between PilController and a real target, for
// the processor-in-the-loop fault tests: it passes every byte through and
// corrupts, repeats, withholds or delays exactly one frame, the
// firmware's answer to sample `at_sample` (or the host's state frame of
// that sample). Frames are altered after COBS decoding and re-encoded, so
// the fault is exactly the one named (a lost payload byte, not a lost
// delimiter).
#pragma once

#include <chrono>
#include <string>
#include <vector>

#include "fingersmc/pil/target.hpp"

namespace fingersmc::pil::test {

enum class InjectedFault {
  drop_byte,             ///< the answer loses one payload byte
  flip_bit,              ///< one payload bit of the answer flips (CRC left as it was)
  flip_bit_to_firmware,  ///< one payload bit of the host's state frame flips
  duplicate,             ///< the answer arrives twice
  skip,                  ///< the answer never arrives
  seq_jump,              ///< the answer's sequence number skips one (CRC recomputed)
  delay,                 ///< the answer is held back for `delay`
};

/// Parses "drop-byte", "flip-bit", "flip-bit-to-firmware", "duplicate",
/// "skip", "seq-jump", "delay"; false for anything else.
bool parseInjectedFault(const std::string& name, InjectedFault& out);

class FaultInjectingTarget final : public Target {
 public:
  FaultInjectingTarget(Target& inner, InjectedFault fault, long at_sample, std::chrono::milliseconds delay);

  void write(const std::uint8_t* data, std::size_t n) override;
  std::size_t read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) override;
  std::string describe() const override { return inner_.describe(); }

 private:
  /// Applies the fault to one answer frame (encoded, without delimiter)
  /// and queues what the host is to receive.
  void corruptAnswer(std::vector<std::uint8_t> frame);
  void queue(const std::vector<std::uint8_t>& frame);

  Target& inner_;
  InjectedFault fault_;
  long at_sample_;
  std::chrono::milliseconds delay_;
  bool armed_ = false;  // the state frame of at_sample went out: its answer is next
  bool done_ = false;
  std::vector<std::uint8_t> from_host_, from_firmware_, ready_;
  Clock::time_point release_{};
};

}  // namespace fingersmc::pil::test
