#pragma once

#include <cstdint>

#include "hal/byte_transport.hpp"

namespace wiper::firmware {

/// A transport that keeps the time its calls take apart. The emulator's simulation bus is host
/// I/O (semihosting calls that wait for the simulated arm): that time is the host's, not the
/// board's, so the control tick's own cost is measured without it.
class TimedTransport final : public hal::ByteTransport {
 public:
  using Clock = std::uint64_t (*)();

  TimedTransport(hal::ByteTransport& inner, Clock clock) : inner_(inner), clock_(clock) {}

  /// The time spent in the inner transport so far.
  std::uint64_t spent_ns() const { return spent_ns_; }

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override {
    const std::uint64_t start = clock_();
    const std::size_t written = inner_.write(bytes);
    spent_ns_ += clock_() - start;
    return written;
  }
  std::size_t do_read(std::span<std::byte> buffer) override {
    const std::uint64_t start = clock_();
    const std::size_t read = inner_.read(buffer);
    spent_ns_ += clock_() - start;
    return read;
  }

  hal::ByteTransport& inner_;
  Clock clock_;
  std::uint64_t spent_ns_ = 0;
};

}  // namespace wiper::firmware
