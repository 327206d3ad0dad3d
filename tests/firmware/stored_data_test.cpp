#include "stored_data.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "hal/little_endian.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Point2;
using wiper::Status;
using wiper::firmware::Model;
using wiper::firmware::Plan;
using wiper::firmware::Primitive;

Primitive sample_primitive() {
  Primitive p;
  std::array<wiper::GaussKernel<float>, 5> kx{};
  std::array<wiper::GaussKernel<float>, 4> ky{};
  for (std::size_t i = 0; i < kx.size(); ++i) {
    kx[i] = {0.01f * static_cast<float>(i + 1), 4.0f * static_cast<float>(i), 20.0f};
  }
  for (std::size_t i = 0; i < ky.size(); ++i) {
    ky[i] = {-0.02f * static_cast<float>(i + 1), 3.0f * static_cast<float>(i), 15.0f};
  }
  p.models[0] = Model::create(kx).value();
  p.models[1] = Model::create(ky).value();
  p.period_s = 1.25f;
  p.nrms = 0.012f;
  for (int i = 0; i < 6; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / 6.0f;
    WIPER_ASSERT(p.hull.push_back(Point2<float>(0.1f * std::cos(a), 0.05f * std::sin(a))) ==
                 Status::ok);
  }
  return p;
}

Plan sample_plan() {
  Plan plan;
  for (std::uint16_t i = 0; i < 5; ++i) {
    wiper::ExecutionCopy<float> copy;
    copy.anchor = Point2<float>(0.1f * i, -0.05f * i);
    copy.rotation_rad = 0.3f * i;
    copy.scale = 1.0f + 0.01f * i;
    copy.first_via = static_cast<std::uint16_t>(plan.via.size());
    copy.via_count = i % 2;  // copies 1 and 3 go around something
    for (std::uint16_t v = 0; v < copy.via_count; ++v) {
      WIPER_ASSERT(plan.via.push_back(Point2<float>(0.5f, 0.01f * i)) == Status::ok);
    }
    WIPER_ASSERT(plan.copies.push_back(copy) == Status::ok);
  }
  return plan;
}

std::array<std::byte, wiper::firmware::kPlanPayloadMax> g_bytes;

}  // namespace

TEST_GROUP(StoredData){};

TEST(StoredData, APrimitiveRoundTripsAndEvaluatesTheSame) {
  const Primitive p = sample_primitive();
  const wiper::Result<std::size_t> n = wiper::firmware::encode(p, g_bytes);
  CHECK_EQUAL(Status::ok, n.status());
  UNSIGNED_LONGS_EQUAL(16 + 9 * 12 + 6 * 8, n.value());
  Primitive back;
  CHECK_EQUAL(Status::ok, wiper::firmware::decode(std::span(g_bytes).first(*n), back));
  DOUBLES_EQUAL(1.25, back.period_s, 0.0);
  DOUBLES_EQUAL(0.012, back.nrms, 1e-9);
  UNSIGNED_LONGS_EQUAL(6, back.hull.size());
  for (int k = 0; k < 50; ++k) {
    const float phase = static_cast<float>(k) / 50.0f;
    DOUBLES_EQUAL(p.models[0].evaluate(phase), back.models[0].evaluate(phase), 0.0);
    DOUBLES_EQUAL(p.models[1].evaluate(phase), back.models[1].evaluate(phase), 0.0);
  }
}

TEST(StoredData, APrimitiveWithBadFieldsIsRefusedAndTheTargetKept) {
  const Primitive p = sample_primitive();
  const std::size_t n = wiper::firmware::encode(p, g_bytes).value();
  Primitive target = p;
  target.period_s = 7.0f;
  auto refused = [&](std::size_t at, std::uint32_t value, Status expected) {
    std::array<std::byte, wiper::firmware::kPrimitivePayloadMax> copy{};
    std::copy_n(g_bytes.begin(), n, copy.begin());
    wiper::hal::LittleEndianWriter(copy, at).u32(value);
    CHECK_EQUAL(expected, wiper::firmware::decode(std::span(copy).first(n), target));
    DOUBLES_EQUAL(7.0, target.period_s, 0.0);
  };
  refused(4, std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN()),
          Status::non_finite_input);
  refused(4, std::bit_cast<std::uint32_t>(0.001f), Status::out_of_range);     // period
  refused(12, 1, Status::corrupt_record);                                     // reserved
  refused(16 + 8, std::bit_cast<std::uint32_t>(2.0f), Status::out_of_range);  // width < 10
  // A weight no stroke has: the weights' sum bounds |f(φ)| and would overflow float
  // (stored_payload_fuzz: weights of -2.3e38 evaluated to -inf).
  refused(16, std::bit_cast<std::uint32_t>(-2.3e38f), Status::out_of_range);
  refused(16, std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity()),
          Status::non_finite_input);
  refused(n - 4, std::bit_cast<std::uint32_t>(std::numeric_limits<float>::infinity()),
          Status::non_finite_input);  // a hull point
  CHECK_EQUAL(Status::corrupt_record,
              wiper::firmware::decode(std::span(g_bytes).first(n - 1), target));
  CHECK_EQUAL(Status::corrupt_record, wiper::firmware::decode({}, target));
  std::array<std::byte, 10> small{};
  CHECK_EQUAL(Status::over_capacity, wiper::firmware::encode(p, small).status());
}

TEST(StoredData, APlanRoundTripsCopyByCopy) {
  const Plan plan = sample_plan();
  const std::size_t n = wiper::firmware::encode(plan, g_bytes).value();
  UNSIGNED_LONGS_EQUAL(4 + 5 * 20 + 2 * 8, n);
  Plan back;
  CHECK_EQUAL(Status::ok, wiper::firmware::decode(std::span(g_bytes).first(n), back));
  UNSIGNED_LONGS_EQUAL(5, back.copies.size());
  UNSIGNED_LONGS_EQUAL(2, back.via.size());
  for (std::size_t i = 0; i < 5; ++i) {
    DOUBLES_EQUAL(plan.copies[i].anchor.x(), back.copies[i].anchor.x(), 0.0);
    DOUBLES_EQUAL(plan.copies[i].anchor.y(), back.copies[i].anchor.y(), 0.0);
    DOUBLES_EQUAL(plan.copies[i].rotation_rad, back.copies[i].rotation_rad, 0.0);
    DOUBLES_EQUAL(plan.copies[i].scale, back.copies[i].scale, 0.0);
    UNSIGNED_LONGS_EQUAL(plan.copies[i].first_via, back.copies[i].first_via);
    UNSIGNED_LONGS_EQUAL(plan.copies[i].via_count, back.copies[i].via_count);
  }
  DOUBLES_EQUAL(0.03, back.via[1].y(), 1e-7);
  // A copy entered elsewhere than its anchor has no field in the record: refused, not dropped.
  for (const bool reversed : {false, true}) {
    Plan entered = sample_plan();
    entered.copies[2].entry_phase = reversed ? 0.0f : 0.25f;
    entered.copies[2].reversed = reversed;
    CHECK_EQUAL(Status::out_of_range, wiper::firmware::encode(entered, g_bytes).status());
  }
}

TEST(StoredData, APlanWithInconsistentWaypointsOrScalesIsRefused) {
  const Plan plan = sample_plan();
  const std::size_t n = wiper::firmware::encode(plan, g_bytes).value();
  Plan target;
  auto refused = [&](std::size_t at, std::uint32_t value, Status expected) {
    std::array<std::byte, wiper::firmware::kPlanPayloadMax> copy{};
    std::copy_n(g_bytes.begin(), n, copy.begin());
    wiper::hal::LittleEndianWriter(copy, at).u32(value);
    CHECK_EQUAL(expected, wiper::firmware::decode(std::span(copy).first(n), target));
    UNSIGNED_LONGS_EQUAL(0, target.copies.size());
  };
  const std::size_t copy1 = 4 + 20;
  refused(copy1 + 12, std::bit_cast<std::uint32_t>(0.0f), Status::out_of_range);  // scale
  refused(copy1 + 16, 0u | 5u << 16, Status::out_of_range);  // waypoints beyond the list
  refused(copy1 + 16, 1u | 1u << 16, Status::out_of_range);  // not where the last one ended
  refused(copy1, std::bit_cast<std::uint32_t>(std::numeric_limits<float>::quiet_NaN()),
          Status::non_finite_input);
  refused(0, 0u | 0u << 16, Status::corrupt_record);  // counts disagree with the length
  std::array<std::byte, 4> empty{};
  CHECK_EQUAL(Status::empty_input, wiper::firmware::decode(empty, target));
}
