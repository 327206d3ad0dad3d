#pragma once

#include <cstdint>

namespace wiper::hal {

/// The control clock: a monotonic count of control ticks (1 kHz: SysTick on Cortex-M, the
/// monotonic clock on the host). The count wraps at 2^32 (49.7 days at 1 kHz): compare ticks by
/// unsigned difference, never by `<`.
class TickSource {
 public:
  std::uint32_t now() const { return do_now(); }
  std::uint32_t rate_hz() const { return do_rate_hz(); }
  /// Sleeps (WFI on target) until the count has advanced at least once; returns the count then.
  std::uint32_t wait_next() { return do_wait_next(); }

 protected:
  TickSource() = default;
  ~TickSource() = default;
  TickSource(const TickSource&) = delete;
  TickSource& operator=(const TickSource&) = delete;

 private:
  virtual std::uint32_t do_now() const = 0;
  virtual std::uint32_t do_rate_hz() const = 0;
  virtual std::uint32_t do_wait_next() = 0;
};

/// Ticks elapsed from `earlier` to `later`, correct across one wrap of the counter.
constexpr std::uint32_t ticks_between(std::uint32_t earlier, std::uint32_t later) {
  return later - earlier;
}

}  // namespace wiper::hal
