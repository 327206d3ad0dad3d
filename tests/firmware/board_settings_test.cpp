#include "board_settings.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <limits>

#include "hal/little_endian.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using wiper::firmware::BoardSettings;

// The payload as docs/persistence.md lays it out, written field by field here.
std::array<std::byte, 48> payload(const std::array<float, 12>& fields) {
  std::array<std::byte, 48> bytes{};
  wiper::hal::LittleEndianWriter w(bytes);
  for (const float f : fields) {
    w.f32(f);
  }
  return bytes;
}

}  // namespace

TEST_GROUP(BoardSettings){};

TEST(BoardSettings, TheRecordIsTheDocumentedLayoutAndRoundTrips) {
  BoardSettings s;
  s.origin = Eigen::Vector3f(0.5f, 0.1f, 0.3f);
  s.normal = Eigen::Vector3f(0.5f, 0.0f, 0.8660254f);  // inclined by 30°
  s.x_axis = Eigen::Vector3f(0.0f, -1.0f, 0.0f);
  s.force_n = 12.5f;
  s.speed = 0.5f;
  s.tool_m = 0.02f;
  std::array<std::byte, 48> bytes{};
  const auto n = encode(s, bytes);
  CHECK_EQUAL(Status::ok, n.status());
  UNSIGNED_LONGS_EQUAL(48, *n);
  const auto expected =
      payload({0.5f, 0.1f, 0.3f, 0.5f, 0.0f, 0.8660254f, 0.0f, -1.0f, 0.0f, 12.5f, 0.5f, 0.02f});
  CHECK(bytes == expected);
  BoardSettings back;
  CHECK_EQUAL(Status::ok, decode(bytes, back));
  CHECK(back.origin == s.origin && back.normal == s.normal && back.x_axis == s.x_axis);
  CHECK(back.force_n == s.force_n && back.speed == s.speed && back.tool_m == s.tool_m);
  // The frame: the normal made unit, the x axis in the plane.
  const auto table = back.table();
  CHECK_EQUAL(Status::ok, table.status());
  DOUBLES_EQUAL(1.0f, table->normal().norm(), 1e-6f);
  DOUBLES_EQUAL(0.0f, table->u().dot(table->normal()), 1e-6f);
  CHECK_EQUAL(Status::over_capacity, encode(s, std::span(bytes).first(47)).status());
}

TEST(BoardSettings, BadValuesAreRefusedWithTheirCauseAndTheTargetKept) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::array<float, 12> good{0.58f, 0, 0.25f, 0, 0, 1, 0, -1, 0, 10, 0.8f, 0};
  struct Case {
    int field;
    float value;
    Status expected;
  };
  for (const Case& c : {Case{0, nan, Status::non_finite_input},
                        Case{5, 0.0f, Status::degenerate_input},   // no normal
                        Case{8, 0.05f, Status::degenerate_input},  // x axis 2.9° off the plane
                        Case{9, 1.9f, Status::out_of_range},       // force under 2 N
                        Case{9, 30.5f, Status::out_of_range},      // over 30 N
                        Case{10, 0.09f, Status::out_of_range},     // speed under 0.1
                        Case{10, 1.01f, Status::out_of_range},     // over 1
                        Case{11, -0.001f, Status::out_of_range},   // a tool radius below 0
                        Case{11, 0.11f, Status::out_of_range},     // over 0.1 m
                        Case{11, nan, Status::non_finite_input}}) {
    std::array<float, 12> fields = good;
    fields[static_cast<std::size_t>(c.field)] = c.value;
    if (c.field == 5) {
      fields[3] = fields[4] = 0.0f;
    }
    BoardSettings kept;
    kept.force_n = 7.0f;
    BoardSettings out = kept;
    CHECK_EQUAL(c.expected, decode(payload(fields), out));
    CHECK(out.force_n == 7.0f);
  }
  BoardSettings out;
  CHECK_EQUAL(Status::ok, decode(payload(good), out));
  const auto bytes = payload(good);
  CHECK_EQUAL(Status::corrupt_record, decode(std::span(bytes).first(47), out));
  // 0.9° off the plane is within the tolerance, and made exact.
  std::array<float, 12> tilted = good;
  tilted[8] = 0.0157f;
  CHECK_EQUAL(Status::ok, decode(payload(tilted), out));
  DOUBLES_EQUAL(0.0f, out.table()->u().dot(out.table()->normal()), 1e-6f);
}
