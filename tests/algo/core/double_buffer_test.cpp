// The lock-free hand-over between the tick and the background: a reader preempted by the
// writer never keeps a half-written value.
#include "algo/core/double_buffer.hpp"

#include "unit_test.hpp"

namespace {

// A value whose copy can be interrupted half-way, as a preempting writer would: the hook runs
// between the two halves of one assignment.
struct Pair {
  int first = 0;
  int second = 0;
  static inline void (*hook)() = nullptr;

  Pair() = default;
  Pair(int a, int b) : first(a), second(b) {}
  Pair(const Pair& other) = default;
  Pair& operator=(const Pair& other) {
    first = other.first;
    if (void (*h)() = hook) {
      hook = nullptr;
      h();
    }
    second = other.second;
    return *this;
  }
};

// The buffer under test (each test has its own) and the writer that preempts its reader.
wiper::DoubleBuffer<Pair>* g_writer = nullptr;

void publish_once() {
  g_writer->publish(Pair(2, 2));
}
void publish_twice() {
  g_writer->publish(Pair(2, 2));
  g_writer->publish(Pair(3, 3));
}

}  // namespace

TEST_GROUP(DoubleBuffer) {
  wiper::DoubleBuffer<Pair> buffer;
  void setup() {
    g_writer = &buffer;
  }
  void teardown() {
    Pair::hook = nullptr;
  }
};

TEST(DoubleBuffer, NothingBeforeTheFirstValueAndEachValueOnce) {
  Pair out(-1, -1);
  std::uint32_t seen = 0;
  CHECK(!buffer.take(out, seen));
  CHECK_EQUAL(-1, out.first);
  buffer.publish(Pair(1, 1));
  CHECK(buffer.take(out, seen));
  CHECK_EQUAL(1, out.first);
  CHECK_EQUAL(1u, seen);
  CHECK(!buffer.take(out, seen));
  buffer.publish(Pair(4, 4));
  buffer.publish(Pair(5, 5));
  CHECK(buffer.take(out, seen));  // the newest only
  CHECK_EQUAL(5, out.first);
  CHECK_EQUAL(3u, buffer.published());
}

TEST(DoubleBuffer, AReaderPreemptedByOnePublishKeepsTheValueItCopied) {
  buffer.publish(Pair(1, 1));
  Pair out;
  std::uint32_t seen = 0;
  Pair::hook = &publish_once;  // fills the other slot mid-copy
  CHECK(buffer.take(out, seen));
  CHECK_EQUAL(1, out.first);
  CHECK_EQUAL(1, out.second);
  CHECK(buffer.take(out, seen));
  CHECK_EQUAL(2, out.first);
  CHECK_EQUAL(2, out.second);
}

TEST(DoubleBuffer, AReaderPreemptedByTwoPublishesCopiesAgainAndNeverTears) {
  buffer.publish(Pair(1, 1));
  Pair out;
  std::uint32_t seen = 0;
  Pair::hook = &publish_twice;  // the second refills the very slot being copied
  CHECK(buffer.take(out, seen));
  CHECK_EQUAL(3, out.first);
  CHECK_EQUAL(3, out.second);
  CHECK_EQUAL(3u, seen);
}
