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

// A run (the bytes between two delimiters) is found with memchr and decoded block by block
// straight into the caller's buffer (cobs_decode) once its delimiter is in: from the chunk
// itself when the run lies whole in it, the usual case, from in_ when it came over several
// reads. Byte by byte, the stuffing's state machine cost ~16 instructions a byte on a
// Cortex-M4 and a copy of the frame; this is about a third of that.
std::size_t CobsFrameTransport::do_receive(std::span<std::byte> buffer) {
  for (;;) {
    if (chunk_next_ == chunk_filled_) {
      chunk_filled_ = stream_.read(chunk_);
      chunk_next_ = 0;
      if (chunk_filled_ == 0) {
        return 0;
      }
    }
    const std::byte* const begin = chunk_.data() + chunk_next_;
    const std::size_t left = chunk_filled_ - chunk_next_;
    const auto* const delimiter = static_cast<const std::byte*>(std::memchr(begin, 0, left));
    const std::size_t length =
        delimiter != nullptr ? static_cast<std::size_t>(delimiter - begin) : left;
    chunk_next_ += delimiter != nullptr ? length + 1 : length;
    if (!discarding_ && run_ + length > in_.size()) {
      ++counters_.overrun;  // longer than any frame: dropped to the next delimiter
      discarding_ = true;
      run_ = 0;
    }
    if (delimiter == nullptr) {
      if (!discarding_) {
        std::memcpy(in_.data() + run_, begin, length);  // the run goes on in the next chunk
        run_ += length;
      }
      continue;
    }
    if (discarding_) {
      discarding_ = false;
      continue;
    }
    std::size_t frame = 0;
    if (run_ == 0) {
      frame = decoded(std::span<const std::byte>(begin, length), buffer);
    } else {
      std::memcpy(in_.data() + run_, begin, length);
      frame = decoded(std::span<const std::byte>(in_.data(), run_ + length), buffer);
      run_ = 0;
    }
    if (frame > 0) {
      return frame;
    }
  }
}

std::size_t CobsFrameTransport::decoded(std::span<const std::byte> run,
                                        std::span<std::byte> buffer) {
  if (run.empty()) {
    return 0;  // two delimiters in a row: the line's idle fill, not a frame
  }
  std::size_t size = 0;
  if (cobs_decode(run, buffer, size) != Status::ok || size == 0) {
    ++counters_.bad_stuffing;  // a block cut short by the delimiter, or too long a frame
    return 0;
  }
  ++counters_.frames_received;
  return size;
}

}  // namespace wiper::hal::bus
