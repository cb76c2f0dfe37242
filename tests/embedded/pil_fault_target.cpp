// SPDX-License-Identifier: BSD-3-Clause
#include "pil_fault_target.hpp"

#include <algorithm>
#include <thread>

#include "fingersmc/pil/messages.h"

namespace fingersmc::pil::test {

namespace {

// The frame before COBS (type, seq, payload, CRC), or empty.
std::vector<std::uint8_t> unstuff(const std::vector<std::uint8_t>& encoded) {
  std::vector<std::uint8_t> raw(FINGERSMC_PIL_MAX_FRAME_BYTES);
  const std::size_t n = fingersmc_pil_cobs_decode(encoded.data(), encoded.size(), raw.data(), raw.size());
  if (n == static_cast<std::size_t>(-1)) return {};
  raw.resize(n);
  return raw;
}

std::vector<std::uint8_t> stuff(const std::vector<std::uint8_t>& raw) {
  std::vector<std::uint8_t> out(FINGERSMC_PIL_COBS_MAX_ENCODED(raw.size()));
  out.resize(fingersmc_pil_cobs_encode(raw.data(), raw.size(), out.data(), out.size()));
  return out;
}

// Splits complete frames (without their delimiters) off the front of `stream`.
std::vector<std::vector<std::uint8_t>> takeFrames(std::vector<std::uint8_t>& stream) {
  std::vector<std::vector<std::uint8_t>> frames;
  for (;;) {
    const auto end = std::find(stream.begin(), stream.end(), std::uint8_t{0});
    if (end == stream.end()) return frames;
    frames.emplace_back(stream.begin(), end);
    stream.erase(stream.begin(), end + 1);
  }
}

// The payload byte the corruptions touch: byte 4 of the payload (the first
// real of a command), clear of the type byte whose loss reads as a type change.
constexpr std::size_t kPayloadByte = FINGERSMC_PIL_HEADER_BYTES + 4u;

}  // namespace

bool parseInjectedFault(const std::string& name, InjectedFault& out) {
  static const std::pair<const char*, InjectedFault> kNames[] = {
      {"drop-byte", InjectedFault::drop_byte},
      {"flip-bit", InjectedFault::flip_bit},
      {"flip-bit-to-firmware", InjectedFault::flip_bit_to_firmware},
      {"duplicate", InjectedFault::duplicate},
      {"skip", InjectedFault::skip},
      {"seq-jump", InjectedFault::seq_jump},
      {"delay", InjectedFault::delay}};
  for (const auto& [n, f] : kNames) {
    if (name == n) {
      out = f;
      return true;
    }
  }
  return false;
}

FaultInjectingTarget::FaultInjectingTarget(Target& inner, InjectedFault fault, long at_sample,
                                           std::chrono::milliseconds delay)
    : inner_(inner), fault_(fault), at_sample_(at_sample), delay_(delay) {}

void FaultInjectingTarget::write(const std::uint8_t* data, std::size_t n) {
  from_host_.insert(from_host_.end(), data, data + n);
  for (std::vector<std::uint8_t> frame : takeFrames(from_host_)) {
    std::vector<std::uint8_t> raw = unstuff(frame);
    if (!done_ && raw.size() > FINGERSMC_PIL_HEADER_BYTES + 4u && raw[0] == FINGERSMC_PIL_STATE) {
      std::size_t at = FINGERSMC_PIL_HEADER_BYTES;
      if (static_cast<long>(fingersmc_pil_get_u32(raw.data(), &at)) == at_sample_) {
        if (fault_ == InjectedFault::flip_bit_to_firmware) {
          raw[kPayloadByte] = static_cast<std::uint8_t>(raw[kPayloadByte] ^ 0x10u);
          frame = stuff(raw);
          done_ = true;
        } else {
          armed_ = true;
        }
      }
    }
    frame.push_back(0);
    inner_.write(frame.data(), frame.size());
  }
}

void FaultInjectingTarget::queue(const std::vector<std::uint8_t>& frame) {
  ready_.insert(ready_.end(), frame.begin(), frame.end());
  ready_.push_back(0);
}

void FaultInjectingTarget::corruptAnswer(std::vector<std::uint8_t> frame) {
  std::vector<std::uint8_t> raw = unstuff(frame);
  switch (fault_) {
    case InjectedFault::drop_byte:
      raw.erase(raw.begin() + static_cast<long>(kPayloadByte));
      queue(stuff(raw));
      break;
    case InjectedFault::flip_bit:
      raw[kPayloadByte] = static_cast<std::uint8_t>(raw[kPayloadByte] ^ 0x10u);
      queue(stuff(raw));
      break;
    case InjectedFault::seq_jump: {
      std::size_t at = 1;
      const std::uint16_t seq = fingersmc_pil_get_u16(raw.data(), &at);
      at = 1;
      fingersmc_pil_put_u16(raw.data(), &at, static_cast<std::uint16_t>(seq + 1u));
      at = raw.size() - FINGERSMC_PIL_CRC_BYTES;
      fingersmc_pil_put_u32(raw.data(), &at,
                            fingersmc_pil_crc32(raw.data(), raw.size() - FINGERSMC_PIL_CRC_BYTES));
      queue(stuff(raw));
      break;
    }
    case InjectedFault::duplicate:
      queue(frame);
      queue(frame);
      break;
    case InjectedFault::skip:
      break;
    case InjectedFault::delay:
      release_ = Clock::now() + delay_;
      queue(frame);
      break;
    case InjectedFault::flip_bit_to_firmware:
      queue(frame);
      break;
  }
}

std::size_t FaultInjectingTarget::read(std::uint8_t* data, std::size_t capacity, Clock::time_point deadline) {
  for (;;) {
    if (!ready_.empty()) {
      if (Clock::now() < release_) {
        std::this_thread::sleep_until(std::min(release_, deadline));
        if (Clock::now() < release_) return 0;
      }
      const std::size_t n = std::min(capacity, ready_.size());
      std::copy(ready_.begin(), ready_.begin() + static_cast<long>(n), data);
      ready_.erase(ready_.begin(), ready_.begin() + static_cast<long>(n));
      return n;
    }
    std::uint8_t buf[256];
    const std::size_t n = inner_.read(buf, sizeof buf, deadline);
    if (n == 0) return 0;
    from_firmware_.insert(from_firmware_.end(), buf, buf + n);
    for (std::vector<std::uint8_t>& frame : takeFrames(from_firmware_)) {
      if (armed_ && !done_) {
        done_ = true;
        corruptAnswer(frame);
      } else {
        queue(frame);
      }
    }
  }
}

}  // namespace fingersmc::pil::test
