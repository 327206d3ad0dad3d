#include "algo/core/static_vector.hpp"

#include <array>
#include <utility>

#include "unit_test.hpp"

TEST_GROUP(StaticVector){};

TEST(StaticVector, StartsEmptyWithItsCompileTimeCapacity) {
  const wiper::StaticVector<int, 4> values;
  CHECK_TRUE(values.empty());
  UNSIGNED_LONGS_EQUAL(0, values.size());
  UNSIGNED_LONGS_EQUAL(4, values.capacity());
}

TEST(StaticVector, PushPastCapacityIsRefusedAndChangesNothing) {
  wiper::StaticVector<int, 3> values;
  for (int i = 1; i <= 3; ++i) {
    CHECK_EQUAL(wiper::Status::ok, values.push_back(10 * i));
  }
  CHECK_TRUE(values.full());
  CHECK_EQUAL(wiper::Status::over_capacity, values.push_back(40));
  UNSIGNED_LONGS_EQUAL(3, values.size());
  LONGS_EQUAL(10, values[0]);
  LONGS_EQUAL(20, values[1]);
  LONGS_EQUAL(30, values.back());
}

TEST(StaticVector, AssignTooManyKeepsTheOldContents) {
  wiper::StaticVector<int, 3> values;
  const std::array<int, 2> two{1, 2};
  const std::array<int, 4> four{5, 6, 7, 8};
  CHECK_EQUAL(wiper::Status::ok, values.assign(two));
  CHECK_EQUAL(wiper::Status::over_capacity, values.assign(four));
  UNSIGNED_LONGS_EQUAL(2, values.size());
  LONGS_EQUAL(1, values[0]);
  LONGS_EQUAL(2, values[1]);
}

TEST(StaticVector, ResizeFillsNewElementsAndRefusesOverCapacity) {
  wiper::StaticVector<double, 5> values;
  CHECK_EQUAL(wiper::Status::ok, values.resize(3, 2.5));
  UNSIGNED_LONGS_EQUAL(3, values.size());
  DOUBLES_EQUAL(2.5, values[2], 0.0);
  CHECK_EQUAL(wiper::Status::over_capacity, values.resize(6));
  UNSIGNED_LONGS_EQUAL(3, values.size());
  CHECK_EQUAL(wiper::Status::ok, values.resize(1));
  UNSIGNED_LONGS_EQUAL(1, values.size());
}

TEST(StaticVector, SpanSeesExactlyTheElements) {
  wiper::StaticVector<int, 8> values;
  for (int i = 0; i < 5; ++i) {
    CHECK_EQUAL(wiper::Status::ok, values.push_back(i * i));
  }
  values.pop_back();
  const std::span<const int> view = std::as_const(values).span();
  UNSIGNED_LONGS_EQUAL(4, view.size());
  int sum = 0;
  for (int v : view) {
    sum += v;
  }
  LONGS_EQUAL(0 + 1 + 4 + 9, sum);
  values.clear();
  CHECK_TRUE(values.span().empty());
}
