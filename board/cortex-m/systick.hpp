#pragma once

#include <cstdint>

#include "hal/tick_source.hpp"

namespace wiper::board {

/// Runs `handler` in the SysTick exception after each count (nullptr: none). The exception is
/// above thread mode, so the handler preempts the main loop; it must not block. Its argument
/// says whether its previous run overran (SysTick came due again before it returned).
void set_systick_handler(void (*handler)(bool previous_overran));

/// The control tick from the core's SysTick timer, clocked by the core clock.
class SysTickSource final : public hal::TickSource {
 public:
  /// Starts SysTick at `rate_hz`. False (and SysTick untouched) if the reload value does not
  /// fit SysTick's 24 bits or the rate does not divide the core clock exactly.
  bool start(std::uint32_t core_hz, std::uint32_t rate_hz);

 private:
  std::uint32_t do_now() const override;
  std::uint32_t do_rate_hz() const override { return rate_hz_; }
  std::uint32_t do_wait_next() override;

  std::uint32_t rate_hz_ = 0;
};

}  // namespace wiper::board
