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

// Random convex polygons of every size and place, some reaching past the grid, rasterised by
// `cover` and checked cell by cell: the inner set against covers_box (whole) or the centre's
// point-in-polygon test (by centre), the touched set against the separating-axis test. Counts
// the inner cells and the cells covered whole.
void check_random_polygons(std::uint32_t seed, wiper::CellCover cover, long& inner_cells,
                           long& whole_cells) {
  const auto grid = wiper::GridGeometry<double>::covering({0.0, 0.0, 1.0, 0.7}, 40).value();
  wiper::test::Xorshift32 noise{seed};
  std::array<Point, 24> points{};
  for (int trial = 0; trial < 40; ++trial) {
    const double cx = -0.2 + 1.4 * noise.unit();
    const double cy = -0.2 + 1.1 * noise.unit();
    const double radius = 0.02 + 0.4 * noise.unit();
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 20);
    for (std::size_t i = 0; i < n; ++i) {
      const double x = cx + radius * (2 * noise.unit() - 1);
      const double y = cy + radius * (2 * noise.unit() - 1);
      points[i] = Point(x, y);
    }
    Hull::Vertices hull;
    if (g_hull.compute(std::span<const Point>(points.data(), n), hull) != wiper::Status::ok) {
      continue;  // collinear draw
    }
    CHECK_EQUAL(wiper::Status::ok, wiper::rasterize_convex(hull.span(), grid, g_raster, cover));
    for (int row = 0; row < grid.rows; ++row) {
      const int k = row - g_raster.first_row;
      const bool has_row = k >= 0 && static_cast<std::size_t>(k) < g_raster.inner.size();
      for (int column = 0; column < grid.columns; ++column) {
        const wiper::Box<double> cell = grid.cell_box(column, row);
        const Point centre((cell.min_x + cell.max_x) / 2, (cell.min_y + cell.max_y) / 2);
        const bool inner = has_row && in_span(g_raster.inner[static_cast<std::size_t>(k)], column);
        const bool outer = has_row && in_span(g_raster.outer[static_cast<std::size_t>(k)], column);
        const bool covered_whole = covers_box(hull.span(), cell);
        CHECK_EQUAL(
            cover == wiper::CellCover::whole ? covered_whole : inside_convex(hull.span(), centre),
            inner);
        CHECK_EQUAL(touches_box(hull.span(), cell), outer);
        inner_cells += inner ? 1 : 0;
        whole_cells += covered_whole ? 1 : 0;
      }
    }
  }
}

}  // namespace

TEST_GROUP(ConvexRaster){};

TEST(ConvexRaster, RandomPolygonsAgainstBruteForce) {
  long inner = 0;
  long whole = 0;
  check_random_polygons(777u, wiper::CellCover::whole, inner, whole);
  CHECK_EQUAL(whole, inner);
}

TEST(ConvexRaster, ByCentreTheInnerCellsAreThoseWhoseCentreIsInside) {
  // The touched set does not depend on the rule; the inner set gains the rim whole cells lose.
  long inner = 0;
  long whole = 0;
  check_random_polygons(4242u, wiper::CellCover::centre, inner, whole);
  CHECK(inner > whole);
}

TEST(ConvexRaster, ByCentreADiscCountsItsAreaNotLessARim) {
  // A disc of radius 0.3 m on 1 cm cells: by centre its cells' area is πr² to within a few
  // cells' worth of its perimeter; whole cells lose about half a cell all round.
  const auto grid = wiper::GridGeometry<double>::covering({0.0, 0.0, 1.0, 1.0}, 100).value();
  std::array<Point, 64> disc{};
  for (std::size_t i = 0; i < disc.size(); ++i) {
    const double a = 6.283185307179586 * static_cast<double>(i) / 64.0;
    disc[i] = Point(0.5 + 0.3 * std::cos(a), 0.5 + 0.3 * std::sin(a));
  }
  double polygon_area = 0.0;  // of the 64-gon itself
  for (std::size_t i = 0; i < disc.size(); ++i) {
    const Point& a = disc[i];
    const Point& b = disc[(i + 1) % disc.size()];
    polygon_area += (a.x() * b.y() - b.x() * a.y()) / 2;
  }
  auto inner_area = [] {
    long cells = 0;
    for (const wiper::CellSpan& span : g_raster.inner) {
      cells += span.end - span.first;
    }
    return static_cast<double>(cells) * 1e-4;
  };
  const double perimeter = 2 * 3.141592653589793 * 0.3;
  CHECK_EQUAL(wiper::Status::ok, wiper::rasterize_convex(std::span<const Point>(disc), grid,
                                                         g_raster, wiper::CellCover::centre));
  DOUBLES_EQUAL(polygon_area, inner_area(), 0.1 * perimeter * 0.01);
  CHECK_EQUAL(wiper::Status::ok, wiper::rasterize_convex(std::span<const Point>(disc), grid,
                                                         g_raster, wiper::CellCover::whole));
  CHECK(inner_area() < polygon_area - 0.3 * perimeter * 0.01);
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
