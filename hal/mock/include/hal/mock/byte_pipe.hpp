#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>

#include "hal/byte_transport.hpp"

namespace wiper::hal::mock {

/// An in-memory pair of byte transports (a null-modem cable): what one end writes the other
/// reads, up to Capacity bytes in flight per direction (a full side takes fewer bytes).
template <std::size_t Capacity = 1024>
class BytePipe {
  struct Ring {
    std::array<std::byte, Capacity> bytes{};
    std::size_t head = 0;
    std::size_t count = 0;
  };

  class End final : public ByteTransport {
   public:
    End(Ring& out, Ring& in) : out_(out), in_(in) {}

   private:
    // By the span (at most two copies, around the ring's end): a benchmark through the pipe
    // then costs what a UART driver's ring or DMA buffer does, not a loop per byte.
    std::size_t do_write(std::span<const std::byte> bytes) override {
      const std::size_t taken = std::min(bytes.size(), Capacity - out_.count);
      const std::size_t tail = (out_.head + out_.count) % Capacity;
      const std::size_t first = std::min(taken, Capacity - tail);
      std::memcpy(out_.bytes.data() + tail, bytes.data(), first);
      std::memcpy(out_.bytes.data(), bytes.data() + first, taken - first);
      out_.count += taken;
      return taken;
    }
    std::size_t do_read(std::span<std::byte> buffer) override {
      const std::size_t given = std::min(buffer.size(), in_.count);
      const std::size_t first = std::min(given, Capacity - in_.head);
      std::memcpy(buffer.data(), in_.bytes.data() + in_.head, first);
      std::memcpy(buffer.data() + first, in_.bytes.data(), given - first);
      in_.head = (in_.head + given) % Capacity;
      in_.count -= given;
      return given;
    }
    Ring& out_;
    Ring& in_;
  };

 public:
  ByteTransport& first() { return first_; }
  ByteTransport& second() { return second_; }

 private:
  Ring a_to_b_;
  Ring b_to_a_;
  End first_{a_to_b_, b_to_a_};
  End second_{b_to_a_, a_to_b_};
};

}  // namespace wiper::hal::mock
