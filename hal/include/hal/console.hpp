#pragma once

#include <cstddef>
#include <string_view>

namespace wiper::hal {

/// A text sink for humans: the semihosting console in QEMU, stdout on the host.
/// Not for the 1 kHz path: a write may block for as long as the host takes to print.
///
/// Virtual interface with a protected, non-virtual destructor: nothing is ever deleted through
/// it, so no deleting destructor (and no operator delete / free) lands in a target image.
class Console {
 public:
  void write(std::string_view text) { do_write(text.data(), text.size()); }
  /// Pushes out anything buffered (a partial line).
  void flush() { do_flush(); }

 protected:
  Console() = default;
  ~Console() = default;
  Console(const Console&) = delete;
  Console& operator=(const Console&) = delete;

 private:
  virtual void do_write(const char* text, std::size_t length) = 0;
  virtual void do_flush() = 0;
};

}  // namespace wiper::hal
