#include "algo/planner/coverage_map.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "algo/geometry/footprint.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

constexpr std::size_t kCells = 100 * 67;
using Region = wiper::Region<float, 8, 2, kCells>;
using Map = wiper::CoverageMap<kCells>;
using Raster = wiper::ConvexFootprintRaster<64>;
using Point = wiper::Point2<float>;
using Footprint = wiper::Footprint<float, 64>;

#if defined(WIPER_TARGET_TESTS)
constexpr int kMoves = 10'000;  // QEMU runs 10x fewer than the host's 10^5
#else
constexpr int kMoves = 100'000;
#endif
constexpr int kCopies = 30;

Region g_region;
Map g_map;
Footprint g_footprint;
std::array<std::uint16_t, kCells> g_counts;  // the test's own count raster
std::array<Raster, kCopies> g_placed;
Raster g_candidate;

// An elliptic stroke, 0.25 × 0.15 m, as its hull of 32 samples.
Footprint::Vertices stroke_hull() {
  std::array<Point, 32> path{};
  for (std::size_t k = 0; k < path.size(); ++k) {
    const float angle = 6.2831853f * static_cast<float>(k) / 32.0f;
    path[k] = Point(0.125f * std::cos(angle), 0.075f * std::sin(angle));
  }
  Footprint::Vertices hull;
  const wiper::Status status = g_footprint.compute(path, 0.0f, hull);
  WIPER_ASSERT(status == wiper::Status::ok);
  return hull;
}

void place(const Footprint::Vertices& hull, float x, float y, float theta, float scale,
           Raster& out) {
  std::array<Point, 64> moved{};
  const float c = scale * std::cos(theta);
  const float s = scale * std::sin(theta);
  for (std::size_t i = 0; i < hull.size(); ++i) {
    moved[i] = Point(c * hull[i].x() - s * hull[i].y() + x, s * hull[i].x() + c * hull[i].y() + y);
  }
  const wiper::Status status = wiper::rasterize_convex(
      std::span<const Point>(moved.data(), hull.size()), g_region.grid(), out);
  WIPER_ASSERT(status == wiper::Status::ok);
}

void count_into(const Raster& raster, int sign) {
  for (std::size_t k = 0; k < raster.inner.size(); ++k) {
    const int row = raster.first_row + static_cast<int>(k);
    for (int c = raster.inner[k].first; c < raster.inner[k].end; ++c) {
      g_counts[g_region.grid().index(c, row)] =
          static_cast<std::uint16_t>(g_counts[g_region.grid().index(c, row)] + sign);
    }
  }
}

// Eq. (10)-(11) written out again from the test's own counts.
std::int64_t reference_error() {
  std::int64_t sum = 0;
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int c = 0; c < g_region.grid().columns; ++c) {
      const std::int64_t p = g_counts[g_region.grid().index(c, r)];
      switch (g_region.cell(c, r)) {
        case wiper::CellClass::inside:
          sum += p == 0 ? 20 : 1 * (p - 1);
          break;
        case wiper::CellClass::outside:
          sum += 5 * p;
          break;
        case wiper::CellClass::forbidden:
        case wiper::CellClass::blocked:
        case wiper::CellClass::wiped:
          break;
      }
    }
  }
  return sum;
}

void make_table_with_a_vase() {
  // 1.0 × 0.6 m inside a 1.2 × 0.8 m raster (0.1 m margin), a square vase keep-out.
  const std::array<Point, 4> table{Point(0, 0), Point(1.0f, 0), Point(1.0f, 0.6f), Point(0, 0.6f)};
  const std::array<Point, 4> vase{Point(0.45f, 0.25f), Point(0.55f, 0.25f), Point(0.55f, 0.35f),
                                  Point(0.45f, 0.35f)};
  const std::array<std::span<const Point>, 1> keep_outs{vase};
  wiper::RegionOptions<float> options;
  options.margin_m = 0.1f;
  const wiper::Status status = Region::from_polygons(table, keep_outs, options, g_region);
  WIPER_ASSERT(status == wiper::Status::ok);
}

// Shoelace area of a counter-clockwise polygon.
double area_of(std::span<const Point> vertices) {
  double twice = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Point& a = vertices[i];
    const Point& b = vertices[(i + 1) % vertices.size()];
    twice += static_cast<double>(a.x() * b.y() - b.x() * a.y());
  }
  return twice / 2.0;
}

using Turn = wiper::ConvexHull<float, 4>;

}  // namespace

TEST_GROUP(CoverageMap){};

TEST(CoverageMap, AnEmptyTableCostsTwentyPerInsideCell) {
  make_table_with_a_vase();
  CHECK_EQUAL(wiper::Status::ok, g_map.reset(g_region));
  LONGS_EQUAL(20 * static_cast<long long>(g_region.inside_cells()), g_map.error());
  LONGS_EQUAL(g_map.full_error(), g_map.error());
}

// Copies placed off the vase and moved at random: the map's incremental ERR, its sums and its
// counts against a full recompute and the test's own counts.
static void check_random_moves() {
  CHECK_EQUAL(wiper::Status::ok, g_map.reset(g_region));
  g_counts.fill(0);
  const Footprint::Vertices hull = stroke_hull();
  wiper::test::Xorshift32 noise{31337u};
  // Start with copies that avoid the vase, then move them at random.
  for (int i = 0; i < kCopies; ++i) {
    do {
      place(hull, -0.05f + 1.1f * noise.unit_float(), -0.05f + 0.7f * noise.unit_float(),
            6.2831853f * noise.unit_float(), 0.9f + 0.4f * noise.unit_float(),
            g_placed[static_cast<std::size_t>(i)]);
    } while (g_map.touches_near_keep_out(g_placed[static_cast<std::size_t>(i)]));
    CHECK_EQUAL(wiper::Status::ok, g_map.add(g_placed[static_cast<std::size_t>(i)]));
    count_into(g_placed[static_cast<std::size_t>(i)], +1);
  }
  int accepted = 0;
  for (int move = 0; move < kMoves; ++move) {
    const auto i = static_cast<std::size_t>(noise.unit_float() * kCopies) % kCopies;
    place(hull, -0.05f + 1.1f * noise.unit_float(), -0.05f + 0.7f * noise.unit_float(),
          6.2831853f * noise.unit_float(), 0.9f + 0.4f * noise.unit_float(), g_candidate);
    if (g_map.touches_near_keep_out(g_candidate)) {
      continue;  // a keep-out is hard: the move is not made
    }
    CHECK_EQUAL(wiper::Status::ok, g_map.remove(g_placed[i]));
    CHECK_EQUAL(wiper::Status::ok, g_map.add(g_candidate));
    count_into(g_placed[i], -1);
    count_into(g_candidate, +1);
    g_placed[i] = g_candidate;
    ++accepted;
  }
  CHECK(accepted > kMoves / 2);
  LONGS_EQUAL(g_map.full_error(), g_map.error());
  LONGS_EQUAL(reference_error(), g_map.error());
  CHECK(g_map.full_counts() == g_map.counts());
  const wiper::CoverageCounts& sums = g_map.counts();
  LONGS_EQUAL(g_map.error(), 20 * sums.uncovered + sums.extra + 5 * sums.outside_covers);
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int c = 0; c < g_region.grid().columns; ++c) {
      UNSIGNED_LONGS_EQUAL(g_counts[g_region.grid().index(c, r)], g_map.count(c, r));
    }
  }
}

TEST(CoverageMap, IncrementalErrorEqualsAFullRecomputeAfterManyRandomMoves) {
  make_table_with_a_vase();
  check_random_moves();
}

TEST(CoverageMap, CellsWipedAlreadyCostNothingCoveredOrNot) {
  // A re-wipe's region: the table's left 40 % wiped. Only the rest counts, empty or covered.
  make_table_with_a_vase();
  const std::size_t inside = g_region.inside_cells();
  std::size_t wiped = 0;
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int c = 0; c < 40; ++c) {
      const bool was_inside = g_region.cell(c, r) == wiper::CellClass::inside;
      CHECK_EQUAL(wiper::Status::ok, g_region.mark_wiped(c, r));
      wiped += was_inside ? 1u : 0u;
      CHECK(!was_inside || g_region.cell(c, r) == wiper::CellClass::wiped);
    }
  }
  CHECK(wiped > 1000);
  UNSIGNED_LONGS_EQUAL(inside - wiped, g_region.inside_cells());
  CHECK_EQUAL(wiper::Status::out_of_range, g_region.mark_wiped(-1, 0));
  CHECK_EQUAL(wiper::Status::ok, g_map.reset(g_region));
  LONGS_EQUAL(20 * static_cast<long long>(g_region.inside_cells()), g_map.error());
  check_random_moves();
}

TEST(CoverageMap, ACellNearAKeepOutIsFoundInAnySpanOfItsRowAndOnlyThere) {
  // Against the region's cells one by one, on every span of every row (words and their edges).
  make_table_with_a_vase();
  CHECK_EQUAL(wiper::Status::ok, g_map.reset(g_region));
  const auto& grid = g_region.grid();
  int forbidden_rows = 0;
  for (int row = 0; row < grid.rows; ++row) {
    bool any = false;
    for (int first = 0; first <= grid.columns; first += 3) {
      for (int end = first; end <= grid.columns; end += 5) {
        bool expected = false;
        for (int c = first; c < end; ++c) {
          expected = expected || g_region.near_keep_out(c, row);
        }
        any = any || expected;
        CHECK_EQUAL(expected, g_map.near_keep_out_in(row, first, end));
      }
    }
    forbidden_rows += any ? 1 : 0;
  }
  CHECK(forbidden_rows > 5);  // the vase crosses rows
}

TEST(CoverageMap, RefusesToRemoveWhatWasNeverAdded) {
  make_table_with_a_vase();
  CHECK_EQUAL(wiper::Status::ok, g_map.reset(g_region));
  const Footprint::Vertices hull = stroke_hull();
  place(hull, 0.2f, 0.2f, 0.0f, 1.0f, g_candidate);
  const std::int64_t before = g_map.error();
  CHECK_EQUAL(wiper::Status::invalid_state, g_map.remove(g_candidate));
  LONGS_EQUAL(before, g_map.error());
  CHECK_EQUAL(wiper::Status::ok, g_map.add(g_candidate));
  CHECK(g_map.error() < before);  // a copy on the table lowers the error
  CHECK_EQUAL(wiper::Status::ok, g_map.remove(g_candidate));
  LONGS_EQUAL(before, g_map.error());
  wiper::ErrorWeights negative;
  negative.outside = -1;
  CHECK_EQUAL(wiper::Status::out_of_range, g_map.reset(g_region, negative));
}

TEST_GROUP(Footprint){};

TEST(Footprint, GrowingByTheToolRadiusAddsTheSpongesBorderFromInside) {
  const Footprint::Vertices hull = stroke_hull();
  std::array<Point, 32> path{};
  for (std::size_t i = 0; i < hull.size(); ++i) {
    path[i] = hull[i];
  }
  Footprint::Vertices grown;
  const float radius = 0.02f;
  CHECK_EQUAL(wiper::Status::ok,
              g_footprint.compute(std::span<const Point>(path.data(), hull.size()), radius, grown));
  double perimeter = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    perimeter += static_cast<double>((hull[(i + 1) % hull.size()] - hull[i]).norm());
  }
  const double area = area_of(hull.span());
  const double grown_area = area_of(grown.span());
  const double r = static_cast<double>(radius);
  const double minkowski = area + perimeter * r + 3.14159265358979 * r * r;
  CHECK(grown_area <= minkowski * (1 + 1e-5));       // never more than the true sum
  CHECK(grown_area >= area + perimeter * r * 0.98);  // and close to it
  for (const Point& p : hull) {                      // it contains the stroke's hull
    for (std::size_t i = 0; i < grown.size(); ++i) {
      CHECK(Turn::cross(grown[i], grown[(i + 1) % grown.size()], p) > 0.0f);
    }
  }
  CHECK_EQUAL(wiper::Status::out_of_range,
              g_footprint.compute(std::span<const Point>(path.data(), hull.size()), -0.01f, grown));
}
