#pragma once

#include <cstddef>

#include "hal/console.hpp"

namespace wiper::board {

/// The console over semihosting. Collects a line and sends it with one SYS_WRITE0: each
/// semihosting call stops the emulated core, so one call per character would crawl.
class SemihostingConsole final : public hal::Console {
 public:
  /// `feed` runs after every line sent from now on (a fatal report's watchdog feed).
  void keep_alive_with(void (*feed)()) { feed_ = feed; }

 private:
  void do_write(const char* text, std::size_t length) override;
  void do_flush() override;

  static constexpr std::size_t kLineCapacity = 160;
  char line_[kLineCapacity + 1] = {};
  std::size_t length_ = 0;
  void (*feed_)() = nullptr;
};

}  // namespace wiper::board
