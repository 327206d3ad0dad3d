#pragma once

#include <array>
#include <cstddef>
#include <cstring>

#include "hal/bus/frame.hpp"
#include "hal/bus/frame_transport.hpp"

namespace wiper::hal::mock {

/// An in-memory pair of frame transports: what one end sends, the other receives, in order,
/// up to Depth frames in flight per direction (more are lost, as on a full bus).
template <std::size_t Depth = 8>
class FramePipe {
  struct Queue {
    std::array<std::array<std::byte, bus::kMaxFrameBytes>, Depth> frames{};
    std::array<std::size_t, Depth> sizes{};
    std::size_t head = 0;
    std::size_t count = 0;

    bool push(std::span<const std::byte> frame) {
      if (count == Depth || frame.size() > bus::kMaxFrameBytes) {
        return false;
      }
      const std::size_t at = (head + count) % Depth;
      std::memcpy(frames[at].data(), frame.data(), frame.size());
      sizes[at] = frame.size();
      ++count;
      return true;
    }
    std::size_t pop(std::span<std::byte> buffer) {
      if (count == 0) {
        return 0;
      }
      const std::size_t size = sizes[head];
      const bool fits = size <= buffer.size();
      if (fits) {
        std::memcpy(buffer.data(), frames[head].data(), size);
      }
      head = (head + 1) % Depth;
      --count;
      return fits ? size : 0;
    }
  };

  class End final : public bus::FrameTransport {
   public:
    End(Queue& out, Queue& in) : out_(out), in_(in) {}

   private:
    bool do_send(std::span<const std::byte> frame) override { return out_.push(frame); }
    std::size_t do_receive(std::span<std::byte> buffer) override { return in_.pop(buffer); }
    Queue& out_;
    Queue& in_;
  };

 public:
  bus::FrameTransport& first() { return first_; }
  bus::FrameTransport& second() { return second_; }

 private:
  Queue a_to_b_;
  Queue b_to_a_;
  End first_{a_to_b_, b_to_a_};
  End second_{b_to_a_, a_to_b_};
};

}  // namespace wiper::hal::mock
