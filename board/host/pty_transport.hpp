#pragma once

#include <string>

#include "hal/byte_transport.hpp"

namespace wiper::board {

/// A byte transport on a POSIX terminal file descriptor, raw and non-blocking: the host's end
/// of a pseudo-terminal pair (a firmware image in QEMU has its UART on the other end, or a
/// test holds both). Loopback only: no network.
class PtyTransport final : public hal::ByteTransport {
 public:
  /// Opens a pseudo-terminal pair and keeps its controller side; slave_path() names the
  /// other side for a peer to open. ok() is false if the system refused.
  PtyTransport();
  /// Opens a terminal device by path (the slave side of someone else's pair), raw mode.
  explicit PtyTransport(const std::string& path);
  ~PtyTransport();
  PtyTransport(const PtyTransport&) = delete;
  PtyTransport& operator=(const PtyTransport&) = delete;

  bool ok() const { return fd_ >= 0; }
  const std::string& slave_path() const { return slave_path_; }

 private:
  std::size_t do_write(std::span<const std::byte> bytes) override;
  std::size_t do_read(std::span<std::byte> buffer) override;

  int fd_ = -1;
  std::string slave_path_;
};

}  // namespace wiper::board
