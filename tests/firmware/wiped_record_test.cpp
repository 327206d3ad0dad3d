#include "wiped_record.hpp"

#include <array>
#include <cmath>
#include <span>

#include "unit_test.hpp"

namespace {

using wiper::Point2;
using wiper::Status;
using Region = wiper::Region<float, 8, 2, wiper::firmware::kMaxCells>;
using P = Point2<float>;

// A 0.3 m × 0.2 m table on 30 × 20 cells of 1 cm (no margin), with or without a 4 cm square
// keep-out at its middle.
void make_table(Region& region, bool keep_out) {
  static const std::array<P, 4> outline{P(0.0f, 0.0f), P(0.3f, 0.0f), P(0.3f, 0.2f), P(0.0f, 0.2f)};
  static const std::array<P, 4> square{P(0.13f, 0.08f), P(0.17f, 0.08f), P(0.17f, 0.12f),
                                       P(0.13f, 0.12f)};
  const std::array<std::span<const P>, 1> keep_outs{std::span<const P>(square)};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 30;
  CHECK_EQUAL(Status::ok, Region::from_polygons(outline,
                                                std::span<const std::span<const P>>(
                                                    keep_outs.data(), keep_out ? 1u : 0u),
                                                options, region));
}

// The samples within `radius` of `p` on a grid of `step` from the origin, columns × rows.
std::size_t samples_within(const P& p, float radius, float step, int columns, int rows) {
  std::size_t count = 0;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const P centre((static_cast<float>(c) + 0.5f) * step, (static_cast<float>(r) + 0.5f) * step);
      count += (centre - p).norm() <= radius ? 1u : 0u;
    }
  }
  return count;
}

}  // namespace

TEST_GROUP(WipedRecord){};

TEST(WipedRecord, MarksTheSamplesUnderTheToolsDiscAndTellsTheCellsStillMissed) {
  static Region region;
  make_table(region, false);
  static wiper::firmware::WipedRecord record;
  CHECK(!record.valid());
  // A 3 cm tool: samples 1 cm apart (its diameter over 6; more than half a 1 cm cell).
  CHECK_EQUAL(Status::ok, record.begin(region, 0.03f, 0.0f));
  DOUBLES_EQUAL(0.01, record.step_m(), 1e-7);
  UNSIGNED_LONGS_EQUAL(30 * 20, record.wanted_samples());
  UNSIGNED_LONGS_EQUAL(600, record.missed_samples());
  DOUBLES_EQUAL(0.0, record.swept_coverage(), 0.0);

  const P at(0.101f, 0.052f);
  record.mark(at);
  const std::size_t under = samples_within(at, 0.03f, 0.01f, 30, 20);
  CHECK(under > 20);  // π · 3² ≈ 28 samples
  UNSIGNED_LONGS_EQUAL(600 - under, record.missed_samples());
  record.mark(at);  // twice is once
  UNSIGNED_LONGS_EQUAL(600 - under, record.missed_samples());
  // The cell under the tool and its neighbours are all wiped; a cell at the disc's edge is not.
  CHECK(!record.missed_near_cell(10, 5));
  CHECK(record.missed_near_cell(12, 5));
  CHECK(record.missed_near_cell(25, 15));

  // Off the record, NaN: nothing marked.
  record.mark(P(5.0f, 5.0f));
  record.mark(P(std::nanf(""), 0.1f));
  record.mark(P(-1e30f, 1e30f));
  UNSIGNED_LONGS_EQUAL(600 - under, record.missed_samples());

  // Swept over the whole table, nothing is missed.
  for (float y = 0.0f; y <= 0.2f; y += 0.02f) {
    for (float x = 0.0f; x <= 0.3f; x += 0.005f) {
      record.mark(P(x, y));
    }
  }
  UNSIGNED_LONGS_EQUAL(0, record.missed_samples());
  DOUBLES_EQUAL(1.0, record.swept_coverage(), 0.0);
  CHECK(!record.missed_near_cell(25, 15));
  record.invalidate();
  CHECK(!record.valid());
}

TEST(WipedRecord, LeavesOutTheKeepOutsBandAndRefusesBadTools) {
  static Region region;
  make_table(region, true);
  static wiper::firmware::WipedRecord record;
  // A band of 1 cm round the 4 × 4 cm keep-out: a 6 × 6 cm square (its rounded corners in).
  CHECK_EQUAL(Status::ok, record.begin(region, 0.03f, 0.01f));
  const std::size_t all = 30 * 20;
  CHECK(record.wanted_samples() < all - 16 && record.wanted_samples() >= all - 36);
  CHECK_EQUAL(Status::out_of_range, record.begin(region, 0.0f, 0.01f));
  CHECK_EQUAL(Status::out_of_range, record.begin(region, 0.5f, 0.01f));
  CHECK_EQUAL(Status::out_of_range, record.begin(region, std::nanf(""), 0.01f));
  CHECK_EQUAL(Status::out_of_range, record.begin(region, 0.03f, -0.01f));
  CHECK(record.valid());  // the refusals left it as it was
}
