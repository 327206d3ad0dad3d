#include "algo/core/result.hpp"

#include "unit_test.hpp"

namespace {

// Counts live instances so the tests can see Result construct and destroy exactly once.
struct Tracked {
  static int live;
  int value;
  explicit Tracked(int v) : value(v) { ++live; }
  Tracked(const Tracked& other) : value(other.value) { ++live; }
  Tracked& operator=(const Tracked&) = default;
  ~Tracked() { --live; }
};
int Tracked::live = 0;

wiper::Result<int> halve_even(int value) {
  if (value % 2 != 0) {
    return wiper::Status::out_of_range;
  }
  return value / 2;
}

}  // namespace

TEST_GROUP(Result){};

TEST(Result, CarriesAValue) {
  const wiper::Result<int> result = halve_even(10);
  CHECK_TRUE(result.ok());
  CHECK_EQUAL(wiper::Status::ok, result.status());
  LONGS_EQUAL(5, result.value());
  LONGS_EQUAL(5, *result);
}

TEST(Result, CarriesTheReasonForNoValue) {
  const wiper::Result<int> result = halve_even(3);
  CHECK_FALSE(result.ok());
  CHECK_EQUAL(wiper::Status::out_of_range, result.status());
  LONGS_EQUAL(-1, result.value_or(-1));
}

TEST(Result, ConstructsAndDestroysItsValueExactlyOnce) {
  Tracked::live = 0;
  {
    wiper::Result<Tracked> holding(Tracked(7));
    LONGS_EQUAL(1, Tracked::live);
    wiper::Result<Tracked> copy = holding;
    LONGS_EQUAL(2, Tracked::live);
    LONGS_EQUAL(7, copy->value);
    wiper::Result<Tracked> failed(wiper::Status::empty_input);
    LONGS_EQUAL(2, Tracked::live);
    copy = failed;  // the old value goes, nothing new is made
    LONGS_EQUAL(1, Tracked::live);
    CHECK_EQUAL(wiper::Status::empty_input, copy.status());
    failed = holding;
    LONGS_EQUAL(2, Tracked::live);
    LONGS_EQUAL(7, failed->value);
  }
  LONGS_EQUAL(0, Tracked::live);
}
