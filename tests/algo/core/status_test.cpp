#include "algo/core/status.hpp"

#include <cstring>

#include "unit_test.hpp"

namespace {

struct NamedStatus {
  wiper::Status status;
  const char* name;
};

// Written out independently of status.cpp: the names are part of the console/JSON contract.
constexpr NamedStatus kAllStatuses[] = {
    {wiper::Status::ok, "ok"},
    {wiper::Status::non_finite_input, "non_finite_input"},
    {wiper::Status::empty_input, "empty_input"},
    {wiper::Status::out_of_range, "out_of_range"},
    {wiper::Status::over_capacity, "over_capacity"},
    {wiper::Status::degenerate_input, "degenerate_input"},
    {wiper::Status::invalid_state, "invalid_state"},
    {wiper::Status::timeout, "timeout"},
    {wiper::Status::too_few_samples, "too_few_samples"},
    {wiper::Status::too_few_cycles, "too_few_cycles"},
    {wiper::Status::constant_signal, "constant_signal"},
    {wiper::Status::non_increasing_time, "non_increasing_time"},
    {wiper::Status::too_few_vertices, "too_few_vertices"},
    {wiper::Status::self_intersecting, "self_intersecting"},
    {wiper::Status::zero_area, "zero_area"},
    {wiper::Status::outside_region, "outside_region"},
    {wiper::Status::unreachable, "unreachable"},
    {wiper::Status::keep_out_contact, "keep_out_contact"},
    {wiper::Status::no_record, "no_record"},
    {wiper::Status::incompatible_version, "incompatible_version"},
    {wiper::Status::malformed_input, "malformed_input"},
    {wiper::Status::bad_encoding, "bad_encoding"},
    {wiper::Status::corrupt_record, "corrupt_record"},
    {wiper::Status::not_erased, "not_erased"},
    {wiper::Status::open_stroke, "open_stroke"},
    {wiper::Status::partial_cycle, "partial_cycle"},
};

wiper::Status fails_with(wiper::Status status) {
  return status;
}

wiper::Status try_twice(wiper::Status first, wiper::Status second, int& steps) {
  WIPER_TRY(fails_with(first));
  ++steps;
  WIPER_TRY(fails_with(second));
  ++steps;
  return wiper::Status::ok;
}

}  // namespace

TEST_GROUP(Status){};

TEST(Status, EveryStatusHasItsEnumeratorName) {
  for (const NamedStatus& entry : kAllStatuses) {
    STRCMP_EQUAL(entry.name, wiper::to_string(entry.status));
  }
}

TEST(Status, AValueOutsideTheEnumerationIsNamedUnknown) {
  STRCMP_EQUAL("unknown_status", wiper::to_string(static_cast<wiper::Status>(200)));
}

TEST(Status, OnlyOkIsOk) {
  for (const NamedStatus& entry : kAllStatuses) {
    CHECK_EQUAL(std::strcmp(entry.name, "ok") == 0, wiper::is_ok(entry.status));
  }
}

TEST(Status, TryReturnsTheFirstFailureAndStopsThere) {
  int steps = 0;
  CHECK_EQUAL(wiper::Status::over_capacity,
              try_twice(wiper::Status::over_capacity, wiper::Status::timeout, steps));
  LONGS_EQUAL(0, steps);

  steps = 0;
  CHECK_EQUAL(wiper::Status::timeout, try_twice(wiper::Status::ok, wiper::Status::timeout, steps));
  LONGS_EQUAL(1, steps);

  steps = 0;
  CHECK_EQUAL(wiper::Status::ok, try_twice(wiper::Status::ok, wiper::Status::ok, steps));
  LONGS_EQUAL(2, steps);
}
