#include "pty_transport.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <cerrno>

namespace wiper::board {
namespace {

bool make_raw(int fd) {
  termios settings{};
  if (tcgetattr(fd, &settings) != 0) {
    return false;
  }
  cfmakeraw(&settings);
  return tcsetattr(fd, TCSANOW, &settings) == 0;
}

}  // namespace

PtyTransport::PtyTransport() {
  const int fd = posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0 || grantpt(fd) != 0 || unlockpt(fd) != 0 || !make_raw(fd)) {
    if (fd >= 0) {
      close(fd);
    }
    return;
  }
  const char* name = ptsname(fd);
  slave_path_ = name != nullptr ? name : "";
  fd_ = fd;
}

PtyTransport::PtyTransport(const std::string& path) {
  const int fd = open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (fd < 0 || !make_raw(fd)) {
    if (fd >= 0) {
      close(fd);
    }
    return;
  }
  fd_ = fd;
}

PtyTransport::~PtyTransport() {
  if (fd_ >= 0) {
    close(fd_);
  }
}

std::size_t PtyTransport::do_write(std::span<const std::byte> bytes) {
  if (fd_ < 0 || bytes.empty()) {
    return 0;
  }
  const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;  // EAGAIN: the line is full for now
}

std::size_t PtyTransport::do_read(std::span<std::byte> buffer) {
  if (fd_ < 0 || buffer.empty()) {
    return 0;
  }
  const ssize_t n = ::read(fd_, buffer.data(), buffer.size());
  return n > 0 ? static_cast<std::size_t>(n) : 0;  // EAGAIN: nothing waiting
}

}  // namespace wiper::board
