// MainLoopWatch: the tick feeds the watchdog while the main loop beats, for `stall_ticks` ticks
// after its last beat, and not after; a beat feeds it again.

#include "main_loop_watch.hpp"
#include "unit_test.hpp"

using wiper::firmware::MainLoopWatch;

TEST_GROUP(MainLoopWatch){};

TEST(MainLoopWatch, FeedsForStallTicksAfterTheLastBeatAndNotAfter) {
  constexpr std::uint32_t kStall = 5;
  MainLoopWatch watch(kStall);
  watch.beat();
  CHECK_TRUE(watch.feed_due());  // the tick of the beat
  for (std::uint32_t tick = 1; tick <= kStall; ++tick) {
    CHECK_TRUE(watch.feed_due());  // quiet, within the limit
  }
  CHECK_FALSE(watch.feed_due());  // the (kStall + 1)-th quiet tick
  CHECK_FALSE(watch.feed_due());
  watch.beat();  // the main loop comes back (too late on hardware: the board has reset)
  CHECK_TRUE(watch.feed_due());
}

TEST(MainLoopWatch, ABeatEveryTickFeedsEveryTick) {
  MainLoopWatch watch(0);
  for (int tick = 0; tick < 100; ++tick) {
    watch.beat();
    CHECK_TRUE(watch.feed_due());
  }
  CHECK_FALSE(watch.feed_due());  // no slack at all: the first quiet tick stops the feeding
}

TEST(MainLoopWatch, SeveralBeatsBetweenTicksCountAsOne) {
  MainLoopWatch watch(2);
  for (int beat = 0; beat < 7; ++beat) {
    watch.beat();
  }
  CHECK_TRUE(watch.feed_due());
  CHECK_TRUE(watch.feed_due());
  CHECK_TRUE(watch.feed_due());
  CHECK_FALSE(watch.feed_due());
}

TEST(MainLoopWatch, NoBeatAtAllStillFeedsForTheFirstStallTicks) {
  // From boot: the main loop has stall_ticks ticks for its first beat.
  MainLoopWatch watch(3);
  CHECK_TRUE(watch.feed_due());
  CHECK_TRUE(watch.feed_due());
  CHECK_TRUE(watch.feed_due());
  CHECK_FALSE(watch.feed_due());
}
