#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstring>
#include <span>

#include "hal/byte_transport.hpp"
#include "semihosting.hpp"

namespace wiper::board {

/// The bus to a simulated arm through two host FIFOs by semihosting (QEMU only): a command goes
/// out in one write, and the next read waits for the arm's answer, which the arm writes in one
/// go (a FIFO write of less than PIPE_BUF arrives whole). Reads between an answer and the next
/// command return nothing at once. That wait is the lock-step with the arm (docs/firmware.md),
/// and it is why this is for simulation only: a real bus never blocks.
class SemihostingPipe final : public hal::ByteTransport {
 public:
  /// Opens `to_arm` for writing, then `from_arm` for reading (the arm opens them in the same
  /// order); false if either cannot be opened.
  bool open(const char* to_arm, const char* from_arm) {
    to_arm_ = semihosting::open(to_arm, 4);
    from_arm_ = to_arm_ >= 0 ? semihosting::open(from_arm, 0) : -1;
    return to_arm_ >= 0 && from_arm_ >= 0;
  }

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override {
    if (to_arm_ < 0 || !semihosting::write(to_arm_, bytes)) {
      return 0;
    }
    awaiting_answer_ = true;
    return bytes.size();
  }
  std::size_t do_read(std::span<std::byte> buffer) override {
    if (next_ == filled_ && awaiting_answer_ && from_arm_ >= 0) {
      awaiting_answer_ = false;
      filled_ = semihosting::read(from_arm_, answer_);
      next_ = 0;
    }
    const std::size_t count = std::min(buffer.size(), filled_ - next_);
    std::memcpy(buffer.data(), answer_.data() + next_, count);
    next_ += count;
    return count;
  }

  std::array<std::byte, 512> answer_{};  ///< one answer, taken from the host in one read
  std::size_t filled_ = 0;
  std::size_t next_ = 0;
  int to_arm_ = -1;
  int from_arm_ = -1;
  bool awaiting_answer_ = false;
};

}  // namespace wiper::board
