#include "board/board.hpp"

#include <array>
#include <cstddef>
#include <cstring>
#include <string_view>

#include "unit_test.hpp"

namespace {

// Polls until `count` ticks have passed, or gives up after `poll_limit` polls.
std::uint32_t ticks_seen_within(std::uint32_t count, std::uint32_t poll_limit) {
  wiper::hal::TickSource& ticks = wiper::board::ticks();
  const std::uint32_t start = ticks.now();
  for (std::uint32_t polls = 0; polls < poll_limit; ++polls) {
    if (wiper::hal::ticks_between(start, ticks.now()) >= count) {
      break;
    }
  }
  return wiper::hal::ticks_between(start, ticks.now());
}

#if defined(WIPER_TARGET_TESTS)
// Touches `bytes` of stack below the caller, so the high-water mark must grow by at least that.
__attribute__((noinline)) std::uint32_t touch_stack(std::size_t bytes) {
  volatile std::uint8_t block[4096];
  std::uint32_t sum = 0;
  for (std::size_t i = 0; i < bytes && i < sizeof(block); ++i) {
    block[i] = static_cast<std::uint8_t>(i);
    sum += block[i];
  }
  return sum;
}
#endif

}  // namespace

TEST_GROUP(Board){void setup(){wiper::board::init();
}
}
;

TEST(Board, DescribesItself) {
  const wiper::board::BoardInfo& info = wiper::board::info();
  CHECK(std::strlen(info.name) > 0);
  CHECK(std::strlen(info.cpu) > 0);
  const std::string_view fpu = info.fpu;
  CHECK(fpu == "none" || fpu == "single" || fpu == "double");
#if defined(WIPER_TARGET_TESTS)
  // The FPU the board claims is the FPU the compiler was told to use.
#if defined(__ARM_FP) && (__ARM_FP & 0x8)
  CHECK(fpu == "double");
#elif defined(__ARM_FP)
  CHECK(fpu == "single");
#else
  CHECK(fpu == "none");
#endif
  UNSIGNED_LONGS_EQUAL(25'000'000u, info.core_hz);
#endif
}

TEST(Board, ControlTickRunsAtOneKilohertz) {
  UNSIGNED_LONGS_EQUAL(1000u, wiper::board::ticks().rate_hz());
  CHECK(ticks_seen_within(20, 100'000'000u) >= 20u);
}

TEST(Board, WaitNextReturnsALaterTick) {
  wiper::hal::TickSource& ticks = wiper::board::ticks();
  const std::uint32_t before = ticks.now();
  const std::uint32_t after = ticks.wait_next();
  CHECK(wiper::hal::ticks_between(before, after) >= 1u);
  CHECK(wiper::hal::ticks_between(after, ticks.now()) < 1000u);
}

TEST(Board, SerialPortTakesBytes) {
  static constexpr std::string_view kText = "board test\r\n";
  wiper::hal::ByteTransport& serial = wiper::board::serial();
  std::size_t sent = 0;
  for (int attempt = 0; attempt < 100'000 && sent < kText.size(); ++attempt) {
    sent += serial.write(std::as_bytes(std::span(kText.substr(sent))));
  }
  UNSIGNED_LONGS_EQUAL(kText.size(), sent);
#if !defined(WIPER_TARGET_TESTS)
  // The host board's serial port is a loopback: what went out comes back.
  std::array<std::byte, 32> received{};
  const std::size_t count = serial.read(received);
  UNSIGNED_LONGS_EQUAL(kText.size(), count);
  CHECK(std::memcmp(received.data(), kText.data(), kText.size()) == 0);
#endif
}

#if defined(WIPER_TARGET_TESTS)
TEST(Board, StackHighWaterMarkSeesDeepCalls) {
  const wiper::board::StackUsage before = wiper::board::stack_usage();
  CHECK(before.used_bytes > 0u);
  CHECK(before.used_bytes < before.size_bytes);
  CHECK(touch_stack(4096) > 0u);
  const wiper::board::StackUsage after = wiper::board::stack_usage();
  CHECK(after.used_bytes >= 4096u);
  CHECK(after.used_bytes >= before.used_bytes);
  UNSIGNED_LONGS_EQUAL(before.size_bytes, after.size_bytes);
}
#endif

TEST(Board, NanosecondClockNeverStepsBack) {
  std::uint64_t previous = wiper::board::now_ns();
  for (int i = 0; i < 20'000; ++i) {
    const std::uint64_t now = wiper::board::now_ns();
    CHECK(now >= previous);
    previous = now;
  }
}

TEST(Board, TheTickNeverRunsAheadOfTheNanosecondClock) {
  wiper::hal::TickSource& ticks = wiper::board::ticks();
  const std::uint32_t first_tick = ticks.wait_next();
  const std::uint64_t start_ns = wiper::board::now_ns();
  std::uint32_t tick = first_tick;
  while (wiper::hal::ticks_between(first_tick, tick) < 20u) {
    tick = ticks.wait_next();
  }
  const std::uint64_t elapsed_ns = wiper::board::now_ns() - start_ns;
  const std::uint64_t elapsed_ticks = wiper::hal::ticks_between(first_tick, tick);
  // Both clocks were read just after a tick edge. The tick count never runs ahead of the clock
  // (by more than the one tick of reading them). It may fall behind: the MPS2 clock counts the
  // CMSDK timer, and QEMU without -icount delivers a late SysTick once for several periods when
  // its host stalls (seen once on m3 in CI: more than 21 ms over 20 ticks); on a board a tick is
  // never lost, and the control tick's overrun count is what watches that.
  CHECK(elapsed_ticks >= 20u);
  CHECK(elapsed_ns + 1'000'000u >= elapsed_ticks * 1'000'000u);
}
