#include "semihosting_console.hpp"

#include "semihosting.hpp"

namespace wiper::board {

void SemihostingConsole::do_write(const char* text, std::size_t length) {
  for (std::size_t i = 0; i < length; ++i) {
    line_[length_++] = text[i];
    if (text[i] == '\n' || length_ == kLineCapacity) {
      do_flush();
    }
  }
}

void SemihostingConsole::do_flush() {
  if (length_ == 0) {
    return;
  }
  line_[length_] = '\0';
  semihosting::write0(line_);
  length_ = 0;
  if (feed_ != nullptr) {
    feed_();
  }
}

}  // namespace wiper::board
