#include "algo/geometry/swept_raster.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "planner_shapes.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<double>;
using Raster = wiper::FootprintRaster<96, 384>;

Raster g_raster;
std::array<Point, 64> g_path;

// Independent oracle: the distance from p to the closed polyline, segment by segment.
double path_distance(std::span<const Point> path, const Point& p) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Point a = path[i];
    const Point b = path[(i + 1) % path.size()];
    const Point ab = b - a;
    const double t = ab.squaredNorm() > 0.0
                         ? std::fmin(1.0, std::fmax(0.0, (p - a).dot(ab) / ab.squaredNorm()))
                         : 0.0;
    best = std::fmin(best, (a + t * ab - p).norm());
  }
  return best;
}

// Whether column c of raster row k is among its wiped spans.
bool wiped_at(const Raster& raster, std::size_t k, int c) {
  bool in = false;
  for (const wiper::CellSpan& s : raster.spans(k)) {
    in = in || (c >= s.first && c < s.end);
  }
  return in;
}

// Every row's spans are non-empty, disjoint, apart (a run is one span) and increasing.
void check_spans(const Raster& raster) {
  for (std::size_t k = 0; k < raster.rows(); ++k) {
    int previous_end = -1;
    for (const wiper::CellSpan& s : raster.spans(k)) {
      CHECK(s.end > s.first);
      CHECK(s.first > previous_end);
      previous_end = s.end;
    }
  }
}

// For random closed paths and radii, every cell against the distance oracle: by centre, wiped
// iff its centre is within the radius (cells within 1e-9 m of the boundary skipped); whole,
// wiped only if every point of a 5 x 5 sample of the cell is within the radius; touched if any
// sample point is.
void check_random_paths(wiper::CellCover cover) {
  wiper::test::Xorshift32 random{77u};
  const wiper::GridGeometry<double> grid{-0.2, -0.15, 0.01, 40, 30};
  for (int trial = 0; trial < 12; ++trial) {
    const std::size_t n = 3 + random.below(20);
    for (std::size_t i = 0; i < n; ++i) {
      g_path[i] = Point(-0.25 + 0.5 * static_cast<double>(random.unit_float()),
                        -0.18 + 0.36 * static_cast<double>(random.unit_float()));
    }
    const std::span<const Point> path(g_path.data(), n);
    const double radius = 0.004 + 0.03 * static_cast<double>(random.unit_float());
    CHECK_EQUAL(wiper::Status::ok,
                wiper::rasterize_swept<double>(path, radius, grid, g_raster, cover));
    check_spans(g_raster);
    for (int r = 0; r < grid.rows; ++r) {
      for (int c = 0; c < grid.columns; ++c) {
        const int k = r - g_raster.first_row;
        const bool in_rows = k >= 0 && k < static_cast<int>(g_raster.rows());
        const auto at = static_cast<std::size_t>(k);
        const bool wiped = in_rows && wiped_at(g_raster, at, c);
        const bool touched = in_rows && c >= g_raster.outer[at].first && c < g_raster.outer[at].end;
        const Point centre(-0.2 + 0.01 * (c + 0.5), -0.15 + 0.01 * (r + 0.5));
        bool all_within = true;
        bool any_within = false;
        for (int i = 0; i < 5; ++i) {
          for (int j = 0; j < 5; ++j) {
            const Point p(-0.2 + 0.01 * (c + 0.25 * i), -0.15 + 0.01 * (r + 0.25 * j));
            const bool within = path_distance(path, p) <= radius;
            all_within = all_within && within;
            any_within = any_within || within;
          }
        }
        if (cover == wiper::CellCover::centre) {
          const double d = path_distance(path, centre);
          if (std::fabs(d - radius) > 1e-9) {
            CHECK_EQUAL(d < radius, wiped);
          }
        } else if (wiped) {
          CHECK(all_within);
        }
        if (any_within || wiped) {
          CHECK(touched);
        }
      }
    }
  }
}

}  // namespace

TEST_GROUP(SweptRaster){};

TEST(SweptRaster, ByCentreACellIsWipedIffItsCentreIsWithinTheRadius) {
  check_random_paths(wiper::CellCover::centre);
}

TEST(SweptRaster, WholeCellsLieWithinTheRadiusAndTouchedCellsHoldEveryPointWithinIt) {
  check_random_paths(wiper::CellCover::whole);
}

// A circle of radius R swept by a disc of r < R: an annulus of area 4πRr, its middle unwiped,
// two spans on the rows through the hole.
TEST(SweptRaster, ALoopSweepsAnAnnulus) {
  wiper::test::fill_ellipse<double>(g_path, 0.0, 0.0, 0.1, 0.1);
  const wiper::GridGeometry<double> grid{-0.2, -0.2, 0.005, 80, 80};
  CHECK_EQUAL(wiper::Status::ok, wiper::rasterize_swept<double>(g_path, 0.03, grid, g_raster,
                                                                wiper::CellCover::centre));
  long cells = 0;
  for (std::size_t k = 0; k < g_raster.rows(); ++k) {
    for (const wiper::CellSpan& s : g_raster.spans(k)) {
      cells += s.end - s.first;
    }
  }
  const double area = static_cast<double>(cells) * 0.005 * 0.005;
  DOUBLES_EQUAL(4.0 * 3.141592653589793 * 0.1 * 0.03, area, 0.02 * area);
  const auto middle = static_cast<std::size_t>(40 - g_raster.first_row);
  UNSIGNED_LONGS_EQUAL(2, g_raster.spans(middle).size());
  CHECK(!wiped_at(g_raster, middle, 40));
  CHECK(wiped_at(g_raster, middle, 40 - 20));  // x = -0.1 + ½ cell: on the circle
}

TEST(SweptRaster, BadInputIsRefused) {
  const wiper::GridGeometry<double> grid{0.0, 0.0, 0.01, 10, 10};
  CHECK_EQUAL(wiper::Status::empty_input,
              wiper::rasterize_swept<double>(std::span<const Point>{}, 0.01, grid, g_raster));
  g_path[0] = Point(0.05, 0.05);
  g_path[1] = Point(NAN, 0.05);
  const std::span<const Point> two(g_path.data(), 2);
  CHECK_EQUAL(wiper::Status::non_finite_input,
              wiper::rasterize_swept<double>(two, 0.01, grid, g_raster));
  const std::span<const Point> one(g_path.data(), 1);
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::rasterize_swept<double>(one, 0.0, grid, g_raster));
  CHECK_EQUAL(
      wiper::Status::non_finite_input,
      wiper::rasterize_swept<double>(one, std::numeric_limits<double>::infinity(), grid, g_raster));
  // One point: a disc.
  CHECK_EQUAL(wiper::Status::ok,
              wiper::rasterize_swept<double>(one, 0.02, grid, g_raster, wiper::CellCover::centre));
  long cells = 0;
  for (std::size_t k = 0; k < g_raster.rows(); ++k) {
    for (const wiper::CellSpan& s : g_raster.spans(k)) {
      cells += s.end - s.first;
    }
  }
  LONGS_EQUAL(12, cells);  // centres within 2 cm of a cell corner: 4 + 8
  wiper::FootprintRaster<2, 8> small;
  CHECK_EQUAL(wiper::Status::over_capacity,
              wiper::rasterize_swept<double>(one, 0.02, grid, small, wiper::CellCover::centre));
}

// The difference of two span lists against a bitset.
TEST(SweptRaster, SpanDifferenceMatchesSets) {
  wiper::test::Xorshift32 random{5u};
  for (int trial = 0; trial < 500; ++trial) {
    std::array<wiper::CellSpan, 6> a{};
    std::array<wiper::CellSpan, 6> b{};
    std::array<bool, 64> in_a{};
    std::array<bool, 64> in_b{};
    auto fill = [&](std::array<wiper::CellSpan, 6>& spans, std::array<bool, 64>& in) {
      int at = static_cast<int>(random.below(4));
      const std::size_t count = random.below(7);
      for (std::size_t i = 0; i < count; ++i) {
        const int first = at + static_cast<int>(random.below(3));
        const int end = first + static_cast<int>(random.below(6));  // empty spans too
        spans[i] = {static_cast<std::int16_t>(first), static_cast<std::int16_t>(end)};
        for (int c = first; c < end; ++c) {
          in[static_cast<std::size_t>(c)] = true;
        }
        at = end + 1;
      }
      return count;
    };
    const std::size_t na = fill(a, in_a);
    const std::size_t nb = fill(b, in_b);
    std::array<int, 64> got{};
    wiper::for_each_span_difference(std::span<const wiper::CellSpan>(a.data(), na),
                                    std::span<const wiper::CellSpan>(b.data(), nb),
                                    [&](int first, int end) {
                                      CHECK(end > first);
                                      for (int c = first; c < end; ++c) {
                                        ++got[static_cast<std::size_t>(c)];
                                      }
                                    });
    for (std::size_t c = 0; c < 64; ++c) {
      LONGS_EQUAL(in_a[c] && !in_b[c] ? 1 : 0, got[c]);
    }
  }
}
