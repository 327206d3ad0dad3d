#include "hal/bus/cobs_frame_transport.hpp"

#include <cstring>

namespace wiper::hal::bus {

bool CobsFrameTransport::do_send(std::span<const std::byte> frame) {
  const std::size_t n = cobs_encode(frame, std::span<std::byte>(out_.data(), out_.size() - 1));
  if (n == 0) {
    return false;
  }
  out_[n] = std::byte{0};
  std::size_t taken = stream_.write(std::span<const std::byte>(out_.data(), n + 1));
  for (std::uint32_t spin = 0; spin < write_spins_ && taken < n + 1; ++spin) {
    taken += stream_.write(std::span<const std::byte>(out_.data() + taken, n + 1 - taken));
  }
  if (taken != n + 1) {
    ++counters_.send_overflow;  // the far end resyncs at the next delimiter
    return false;
  }
  ++counters_.frames_sent;
  return true;
}

// COBS is undone as the bytes arrive, in one pass: a code byte opens a block of code − 1 data
// bytes, and the zero it stands for is written when the next block opens (the last block's
// is not part of the frame). The state lives in locals while a chunk is scanned: stores of
// std::byte may alias the members, which would be reloaded at every byte otherwise.
std::size_t CobsFrameTransport::do_receive(std::span<std::byte> buffer) {
  std::size_t run = run_;
  std::size_t size = in_size_;
  std::uint32_t block_left = block_left_;
  bool zero_pending = zero_pending_;
  bool discarding = discarding_;
  std::byte* const decoded = in_.data();
  const std::size_t capacity = in_.size();
  for (;;) {
    if (chunk_next_ == chunk_filled_) {
      chunk_filled_ = stream_.read(chunk_);
      chunk_next_ = 0;
      if (chunk_filled_ == 0) {
        break;
      }
    }
    const std::byte* at = chunk_.data() + chunk_next_;
    const std::byte* const end = chunk_.data() + chunk_filled_;
    for (; at != end && *at != std::byte{0}; ++at) {
      if (discarding) {
        continue;
      }
      if (++run > capacity) {
        ++counters_.overrun;  // longer than any frame: dropped to the next delimiter
        discarding = true;
      } else if (block_left > 0) {
        decoded[size++] = *at;
        --block_left;
      } else {
        if (zero_pending) {
          decoded[size++] = std::byte{0};
        }
        const auto code = static_cast<std::uint32_t>(*at);
        block_left = code - 1u;
        zero_pending = code != 0xFFu;
      }
    }
    chunk_next_ = static_cast<std::size_t>(at - chunk_.data());
    if (at == end) {
      continue;  // the run goes on in the next chunk
    }
    ++chunk_next_;  // past the delimiter: one run ends
    const bool whole = !discarding && run > 0 && block_left == 0;
    const bool broken = !discarding && run > 0 && !whole;
    const std::size_t frame = size;
    discarding = false;
    run = 0;
    size = 0;
    block_left = 0;
    zero_pending = false;
    if (broken || (whole && frame > buffer.size())) {
      ++counters_.bad_stuffing;  // a block cut short by the delimiter, or too long a frame
      continue;
    }
    if (whole) {
      std::memcpy(buffer.data(), decoded, frame);
      ++counters_.frames_received;
      run_ = run;
      in_size_ = size;
      block_left_ = block_left;
      zero_pending_ = zero_pending;
      discarding_ = discarding;
      return frame;
    }
  }
  run_ = run;
  in_size_ = size;
  block_left_ = block_left;
  zero_pending_ = zero_pending;
  discarding_ = discarding;
  return 0;
}

}  // namespace wiper::hal::bus
