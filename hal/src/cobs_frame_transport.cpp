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

std::size_t CobsFrameTransport::do_receive(std::span<std::byte> buffer) {
  for (;;) {
    if (chunk_next_ == chunk_filled_) {
      chunk_filled_ = stream_.read(chunk_);
      chunk_next_ = 0;
      if (chunk_filled_ == 0) {
        return 0;
      }
    }
    // The run up to the next delimiter in this chunk (or the chunk's end), taken whole.
    const std::byte* from = chunk_.data() + chunk_next_;
    const std::size_t left = chunk_filled_ - chunk_next_;
    const void* zero = std::memchr(from, 0, left);
    const std::size_t run =
        zero != nullptr ? static_cast<std::size_t>(static_cast<const std::byte*>(zero) - from)
                        : left;
    chunk_next_ += zero != nullptr ? run + 1 : run;
    if (!discarding_) {
      if (in_size_ + run > in_.size()) {
        ++counters_.overrun;  // longer than any frame: dropped to the next delimiter
        discarding_ = true;
        in_size_ = 0;
      } else {
        std::memcpy(in_.data() + in_size_, from, run);
        in_size_ += run;
      }
    }
    if (zero == nullptr) {
      continue;
    }
    // A delimiter: one run ends.
    const std::size_t encoded = in_size_;
    in_size_ = 0;
    if (discarding_ || encoded == 0) {
      discarding_ = false;
      continue;
    }
    std::size_t size = 0;
    if (cobs_decode(std::span<const std::byte>(in_.data(), encoded), buffer, size) !=
        Status::ok) {
      ++counters_.bad_stuffing;
      continue;
    }
    ++counters_.frames_received;
    return size;
  }
}

}  // namespace wiper::hal::bus
