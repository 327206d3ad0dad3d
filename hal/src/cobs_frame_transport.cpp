#include "hal/bus/cobs_frame_transport.hpp"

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
  std::byte b{};
  while (stream_.read(std::span<std::byte>(&b, 1)) == 1) {
    if (b != std::byte{0}) {
      if (discarding_) {
        continue;
      }
      if (in_size_ == in_.size()) {
        ++counters_.overrun;
        discarding_ = true;
        in_size_ = 0;
        continue;
      }
      in_[in_size_++] = b;
      continue;
    }
    // A delimiter: one run ends.
    const std::size_t run = in_size_;
    in_size_ = 0;
    if (discarding_ || run == 0) {
      discarding_ = false;
      continue;
    }
    std::size_t size = 0;
    if (cobs_decode(std::span<const std::byte>(in_.data(), run), buffer, size) != Status::ok) {
      ++counters_.bad_stuffing;
      continue;
    }
    ++counters_.frames_received;
    return size;
  }
  return 0;
}

}  // namespace wiper::hal::bus
