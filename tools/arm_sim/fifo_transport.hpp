#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <string>

#include "hal/byte_transport.hpp"

namespace wiper::tools {

/// The arm's end of the simulation bus on two FIFOs (the board's end is
/// board::SemihostingPipe): commands are read without waiting, each answer is written whole in
/// one write (under PIPE_BUF, so the board's single read takes all of it).
class FifoTransport final : public hal::ByteTransport {
 public:
  /// Opens `to_arm` for reading (at once), then `from_arm` for writing (waits for the board to
  /// open it), the order the board opens them in.
  FifoTransport(const std::string& to_arm, const std::string& from_arm) {
    in_ = ::open(to_arm.c_str(), O_RDONLY | O_NONBLOCK);
    out_ = in_ >= 0 ? ::open(from_arm.c_str(), O_WRONLY) : -1;
  }
  ~FifoTransport() {
    if (in_ >= 0) {
      ::close(in_);
    }
    if (out_ >= 0) {
      ::close(out_);
    }
  }
  FifoTransport(const FifoTransport&) = delete;
  FifoTransport& operator=(const FifoTransport&) = delete;

  bool ok() const { return in_ >= 0 && out_ >= 0; }

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override {
    const ssize_t n = ::write(out_, bytes.data(), bytes.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;
  }
  std::size_t do_read(std::span<std::byte> buffer) override {
    const ssize_t n = ::read(in_, buffer.data(), buffer.size());
    return n > 0 ? static_cast<std::size_t>(n) : 0;  // EAGAIN, or no writer yet
  }

  int in_ = -1;
  int out_ = -1;
};

}  // namespace wiper::tools
