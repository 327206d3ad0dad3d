#pragma once

#include <cstddef>
#include <string_view>

#include "hal/console.hpp"

namespace wiper::test {

/// A Console that keeps what is written (up to a fixed size), for tests that check text.
class CapturingConsole final : public hal::Console {
 public:
  std::string_view text() const { return {buffer_, length_}; }
  void clear() { length_ = 0; }
  bool overflowed() const { return overflowed_; }

 private:
  void do_write(const char* text, std::size_t length) override {
    for (std::size_t i = 0; i < length; ++i) {
      if (length_ == sizeof(buffer_)) {
        overflowed_ = true;
        return;
      }
      buffer_[length_++] = text[i];
    }
  }
  void do_flush() override {}

  char buffer_[512] = {};
  std::size_t length_ = 0;
  bool overflowed_ = false;
};

}  // namespace wiper::test
