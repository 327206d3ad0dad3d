#pragma once

#include <array>
#include <cstddef>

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
    std::size_t do_write(std::span<const std::byte> bytes) override {
      std::size_t taken = 0;
      while (taken < bytes.size() && out_.count < Capacity) {
        out_.bytes[(out_.head + out_.count) % Capacity] = bytes[taken++];
        ++out_.count;
      }
      return taken;
    }
    std::size_t do_read(std::span<std::byte> buffer) override {
      std::size_t given = 0;
      while (given < buffer.size() && in_.count > 0) {
        buffer[given++] = in_.bytes[in_.head];
        in_.head = (in_.head + 1) % Capacity;
        --in_.count;
      }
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
