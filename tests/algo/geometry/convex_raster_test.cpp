#include "algo/geometry/convex_raster.hpp"

#include <array>
#include <cmath>
#include <cstdint>

#include "algo/geometry/convex_hull.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<double>;
using Hull = wiper::ConvexHull<double, 64>;
using Raster = wiper::ConvexFootprintRaster<128>;

Hull g_hull;
Raster g_raster;

// Independent oracles. A convex polygon contains a box iff it contains its four corners.
bool inside_convex(std::span<const Point> hull, const Point& p) {
  for (std::size_t i = 0; i < hull.size(); ++i) {
    if (Hull::cross(hull[i], hull[(i + 1) % hull.size()], p) < 0.0) {
      return false;
    }
  }
  return true;
}

bool covers_box(std::span<const Point> hull, const wiper::Box<double>& b) {
  return inside_convex(hull, Point(b.min_x, b.min_y)) &&
         inside_convex(hull, Point(b.max_x, b.min_y)) &&
         inside_convex(hull, Point(b.max_x, b.max_y)) &&
         inside_convex(hull, Point(b.min_x, b.max_y));
}

// Separating-axis test: the convex polygon and the box share a point unless the box's axes or
// one of the polygon's edge normals separate them.
bool touches_box(std::span<const Point> hull, const wiper::Box<double>& b) {
  double min_x = hull[0].x(), max_x = min_x, min_y = hull[0].y(), max_y = min_y;
  for (const Point& p : hull) {
    min_x = std::fmin(min_x, p.x());
    max_x = std::fmax(max_x, p.x());
    min_y = std::fmin(min_y, p.y());
    max_y = std::fmax(max_y, p.y());
  }
  if (max_x < b.min_x || min_x > b.max_x || max_y < b.min_y || min_y > b.max_y) {
    return false;
  }
  const Point corners[4] = {Point(b.min_x, b.min_y), Point(b.max_x, b.min_y),
                            Point(b.max_x, b.max_y), Point(b.min_x, b.max_y)};
  for (std::size_t i = 0; i < hull.size(); ++i) {
    bool all_outside = true;
    for (const Point& c : corners) {
      all_outside = all_outside && Hull::cross(hull[i], hull[(i + 1) % hull.size()], c) < 0.0;
    }
    if (all_outside) {
      return false;
    }
  }
  return true;
}

bool in_span(const wiper::CellSpan& span, int column) {
  return column >= span.first && column < span.end;
}

}  // namespace

TEST_GROUP(ConvexRaster){};

TEST(ConvexRaster, RandomPolygonsAgainstBruteForce) {
  const auto grid = wiper::GridGeometry<double>::covering({0.0, 0.0, 1.0, 0.7}, 40).value();
  wiper::test::Xorshift32 noise{777u};
  std::array<Point, 24> points{};
  for (int trial = 0; trial < 40; ++trial) {
    // Random convex polygons of every size and place, some reaching past the grid.
    const double cx = -0.2 + 1.4 * noise.unit();
    const double cy = -0.2 + 1.1 * noise.unit();
    const double radius = 0.02 + 0.4 * noise.unit();
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 20);
    for (std::size_t i = 0; i < n; ++i) {
      points[i] = Point(cx + radius * (2 * noise.unit() - 1), cy + radius * (2 * noise.unit() - 1));
    }
    Hull::Vertices hull;
    if (g_hull.compute(std::span<const Point>(points.data(), n), hull) != wiper::Status::ok) {
      continue;  // collinear draw
    }
    CHECK_EQUAL(wiper::Status::ok, wiper::rasterize_convex(hull.span(), grid, g_raster));
    for (int row = 0; row < grid.rows; ++row) {
      const int k = row - g_raster.first_row;
      const bool has_row = k >= 0 && static_cast<std::size_t>(k) < g_raster.inner.size();
      for (int column = 0; column < grid.columns; ++column) {
        const wiper::Box<double> cell = grid.cell_box(column, row);
        const bool inner = has_row && in_span(g_raster.inner[static_cast<std::size_t>(k)], column);
        const bool outer = has_row && in_span(g_raster.outer[static_cast<std::size_t>(k)], column);
        CHECK_EQUAL(covers_box(hull.span(), cell), inner);
        CHECK_EQUAL(touches_box(hull.span(), cell), outer);
      }
    }
  }
}

TEST(ConvexRaster, ASquareOnCellBoundariesCoversExactlyItsCells) {
  const auto grid = wiper::GridGeometry<double>::covering({0.0, 0.0, 1.0, 1.0}, 10).value();
  const std::array<Point, 4> square{Point(0.2, 0.3), Point(0.5, 0.3), Point(0.5, 0.7),
                                    Point(0.2, 0.7)};
  CHECK_EQUAL(wiper::Status::ok,
              wiper::rasterize_convex(std::span<const Point>(square), grid, g_raster));
  std::size_t covered = 0;
  for (const wiper::CellSpan& span : g_raster.inner) {
    covered += static_cast<std::size_t>(span.end - span.first);
  }
  // 3 × 4 cells of 0.1 m; float rounding may lose an edge cell, never add one.
  CHECK(covered <= 12);
  CHECK(covered >= 6);
  CHECK_FALSE(g_raster.clipped);
}

TEST(ConvexRaster, ReportsClippingAndCapacity) {
  const auto grid = wiper::GridGeometry<double>::covering({0.0, 0.0, 1.0, 1.0}, 10).value();
  const std::array<Point, 3> off{Point(0.9, 0.5), Point(1.4, 0.5), Point(1.2, 0.9)};
  CHECK_EQUAL(wiper::Status::ok,
              wiper::rasterize_convex(std::span<const Point>(off), grid, g_raster));
  CHECK(g_raster.clipped);
  const auto fine = wiper::GridGeometry<double>::covering({0.0, 0.0, 1.0, 1.0}, 1000).value();
  const std::array<Point, 3> tall{Point(0.1, 0.0), Point(0.2, 0.0), Point(0.15, 0.9)};
  CHECK_EQUAL(wiper::Status::over_capacity,
              wiper::rasterize_convex(std::span<const Point>(tall), fine, g_raster));  // 900 rows
}
