#include "algo/planner/region.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "algo/planner/reach_mask.hpp"
#include "unit_test.hpp"

namespace {

using Region = wiper::Region<double, 16, 4, 16384>;
using Point = Region::Point;
using wiper::CellClass;

Region g_region;  // 16 KiB of cells: static

const std::array<Point, 4> kTable{Point(0, 0), Point(1.2, 0), Point(1.2, 0.8), Point(0, 0.8)};

std::size_t count(CellClass kind) {
  std::size_t n = 0;
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int c = 0; c < g_region.grid().columns; ++c) {
      n += g_region.cell(c, r) == kind ? 1u : 0u;
    }
  }
  return n;
}

}  // namespace

TEST_GROUP(Region){};

TEST(Region, ATableOnTheDefaultRaster) {
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, {}, {}, g_region));
  // 100 cells of 12 mm along 1.2 m; 0.8 m needs 66.7 rows: 67, the last one touched in part.
  LONGS_EQUAL(100, g_region.grid().columns);
  LONGS_EQUAL(67, g_region.grid().rows);
  DOUBLES_EQUAL(0.012, g_region.grid().cell_m, 1e-15);
  UNSIGNED_LONGS_EQUAL(100 * 67, g_region.inside_cells());  // every cell the table touches
}

TEST(Region, ACellForbiddenAfterTheFactLeavesWhatIsToBeWipedAndItsNeighboursBestEffort) {
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, {}, {}, g_region));
  CHECK_EQUAL(wiper::Status::ok, g_region.forbid(10, 20));
  CHECK_EQUAL(wiper::Status::ok, g_region.forbid(10, 20));  // twice: counted once
  CHECK(g_region.cell(10, 20) == CellClass::forbidden);
  UNSIGNED_LONGS_EQUAL(100 * 67 - 1, g_region.inside_cells());
  UNSIGNED_LONGS_EQUAL(1, count(CellClass::forbidden));
  std::size_t best_effort = 0;
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int c = 0; c < g_region.grid().columns; ++c) {
      best_effort += g_region.best_effort(c, r) ? 1u : 0u;
    }
  }
  UNSIGNED_LONGS_EQUAL(8, best_effort);  // the ring of eight around it
  CHECK(g_region.best_effort(9, 19) && g_region.best_effort(11, 21) &&
        !g_region.best_effort(10, 20));
  // Off the grid: refused, nothing changed.
  CHECK_EQUAL(wiper::Status::out_of_range, g_region.forbid(100, 0));
  CHECK_EQUAL(wiper::Status::out_of_range, g_region.forbid(0, -1));
  UNSIGNED_LONGS_EQUAL(100 * 67 - 1, g_region.inside_cells());
}

TEST(Region, WholeCellsAKeepOutForbidsEveryCellItTouches) {
  // A laptop, 0.30 × 0.20 m at (0.5, 0.3): it touches cells whose closed box meets it.
  const std::array<Point, 4> laptop{Point(0.5, 0.3), Point(0.8, 0.3), Point(0.8, 0.5),
                                    Point(0.5, 0.5)};
  const std::array<std::span<const Point>, 1> keep_outs{laptop};
  wiper::RegionOptions<double> options;
  options.cells_along_longer_side = 120;  // 10 mm cells
  options.cover = wiper::CellCover::whole;
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, keep_outs, options, g_region));
  // Independently: columns touching [0.5, 0.8] are floor(0.5/0.01 − ε) … floor(0.8/0.01 + ε).
  std::size_t expected = 0;
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int c = 0; c < g_region.grid().columns; ++c) {
      const wiper::Box<double> b = g_region.grid().cell_box(c, r);
      const bool touches = b.max_x >= 0.5 && b.min_x <= 0.8 && b.max_y >= 0.3 && b.min_y <= 0.5;
      CHECK_EQUAL(touches, g_region.cell(c, r) == CellClass::forbidden);
      expected += touches ? 1u : 0u;
    }
  }
  UNSIGNED_LONGS_EQUAL(expected, count(CellClass::forbidden));
  UNSIGNED_LONGS_EQUAL(120 * 80 - expected, g_region.inside_cells());
  UNSIGNED_LONGS_EQUAL(1, g_region.keep_outs().size());
}

TEST(Region, ByCentreACellIsForbiddenOnlyWithItsCentreNearAKeepOutButTestedOnAnyContact) {
  // A laptop whose edges run through the cells (0.507 … 0.793 × 0.307 … 0.493 on 10 mm cells),
  // 1 mm clearance: a cell is forbidden when its centre is within 1 mm (per axis) of it, near
  // the keep-out when its closed box is within 1 mm, inside otherwise.
  const std::array<Point, 4> laptop{Point(0.507, 0.307), Point(0.793, 0.307), Point(0.793, 0.493),
                                    Point(0.507, 0.493)};
  const std::array<std::span<const Point>, 1> keep_outs{laptop};
  wiper::RegionOptions<double> options;
  options.cells_along_longer_side = 120;
  options.cover_with_keep_outs = wiper::CellCover::centre;
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, keep_outs, options, g_region));
  CHECK(g_region.cover() == wiper::CellCover::centre);
  const double c = 0.001;
  std::size_t forbidden = 0;
  std::size_t near_only = 0;
  for (int r = 0; r < g_region.grid().rows; ++r) {
    for (int col = 0; col < g_region.grid().columns; ++col) {
      const wiper::Box<double> b = g_region.grid().cell_box(col, r);
      const double x = (b.min_x + b.max_x) / 2;
      const double y = (b.min_y + b.max_y) / 2;
      const bool centre_near = x + c >= 0.507 && x - c <= 0.793 && y + c >= 0.307 && y - c <= 0.493;
      const bool box_near = b.max_x + c >= 0.507 && b.min_x - c <= 0.793 && b.max_y + c >= 0.307 &&
                            b.min_y - c <= 0.493;
      CHECK_EQUAL(centre_near, g_region.cell(col, r) == CellClass::forbidden);
      CHECK_EQUAL(box_near, g_region.near_keep_out(col, r));
      forbidden += centre_near ? 1u : 0u;
      near_only += box_near && !centre_near ? 1u : 0u;
    }
  }
  UNSIGNED_LONGS_EQUAL(28 * 18, forbidden);            // centres 0.515 … 0.785 × 0.315 … 0.485
  UNSIGNED_LONGS_EQUAL(30 * 20 - 28 * 18, near_only);  // the ring of grazed cells, wiped by centre
  UNSIGNED_LONGS_EQUAL(120 * 80 - forbidden, g_region.inside_cells());
}

TEST(Region, TheNotchOfAnLShapedWorktopIsOutsideAndMarginCellsToo) {
  const std::array<Point, 6> l_shape{Point(0, 0),     Point(1.0, 0),   Point(1.0, 0.4),
                                     Point(0.4, 0.4), Point(0.4, 1.0), Point(0, 1.0)};
  wiper::RegionOptions<double> options;
  options.cells_along_longer_side = 60;
  options.margin_m = 0.1;  // 1.2 m across with the margin: 20 mm cells, 5 of them margin
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(l_shape, {}, options, g_region));
  LONGS_EQUAL(60, g_region.grid().columns);
  CHECK(g_region.cell(0, 0) == CellClass::outside);    // margin
  CHECK(g_region.cell(10, 10) == CellClass::inside);   // (0.1, 0.1) m on the worktop
  CHECK(g_region.cell(45, 45) == CellClass::outside);  // (0.8, 0.8) m: the notch
  CHECK(g_region.cell(10, 45) == CellClass::inside);   // (0.1, 0.8) m: the arm of the L
  // The L (0.64 m²) lies on cell borders here: its inside cells are exactly its area.
  DOUBLES_EQUAL(0.64, static_cast<double>(g_region.inside_cells()) * 0.02 * 0.02, 1e-9);
}

TEST(Region, FromAMaskGivenDirectly) {
  const std::array<std::uint8_t, 6> mask{0, 1, 1, 2, 1, 0};
  CHECK_EQUAL(wiper::Status::ok, Region::from_mask(3, 2, 0.05, -0.1, 0.2, mask, g_region));
  UNSIGNED_LONGS_EQUAL(3, g_region.inside_cells());
  CHECK(g_region.cell(0, 1) == CellClass::forbidden);
  CHECK(g_region.cell(2, 1) == CellClass::outside);
  DOUBLES_EQUAL(-0.05, g_region.grid().cell_box(1, 0).min_x, 1e-15);
}

TEST(Region, RefusesEveryKindOfBadRegionAndKeepsTheOldOne) {
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, {}, {}, g_region));
  const std::array<Point, 2> line{Point(0, 0), Point(1, 0)};
  CHECK_EQUAL(wiper::Status::too_few_vertices, Region::from_polygons(line, {}, {}, g_region));
  const std::array<Point, 4> bow_tie{Point(0, 0), Point(1, 1), Point(1, 0), Point(0, 1)};
  CHECK_EQUAL(wiper::Status::self_intersecting, Region::from_polygons(bow_tie, {}, {}, g_region));
  const std::array<Point, 3> flat{Point(0, 0), Point(1, 0), Point(2, 0)};
  CHECK_EQUAL(wiper::Status::zero_area, Region::from_polygons(flat, {}, {}, g_region));
  const std::array<Point, 3> nan{Point(0, 0), Point(std::numeric_limits<double>::infinity(), 0),
                                 Point(0, 1)};
  CHECK_EQUAL(wiper::Status::non_finite_input, Region::from_polygons(nan, {}, {}, g_region));
  const std::array<Point, 4> away{Point(2, 2), Point(3, 2), Point(3, 3), Point(2, 3)};
  const std::array<std::span<const Point>, 1> outside{away};
  CHECK_EQUAL(wiper::Status::outside_region, Region::from_polygons(kTable, outside, {}, g_region));
  const std::array<std::span<const Point>, 5> too_many{away, away, away, away, away};
  CHECK_EQUAL(wiper::Status::over_capacity, Region::from_polygons(kTable, too_many, {}, g_region));
  wiper::RegionOptions<double> fine;
  fine.cells_along_longer_side = 1000;  // 1000 × 667 cells > 16384
  CHECK_EQUAL(wiper::Status::over_capacity, Region::from_polygons(kTable, {}, fine, g_region));
  const std::array<std::uint8_t, 4> mask{1, 3, 0, 0};
  CHECK_EQUAL(wiper::Status::out_of_range, Region::from_mask(2, 2, 0.01, 0, 0, mask, g_region));
  CHECK_EQUAL(wiper::Status::degenerate_input, Region::from_mask(3, 2, 0.01, 0, 0, mask, g_region));
  const std::array<std::uint8_t, 4> empty{0, 0, 2, 0};
  CHECK_EQUAL(wiper::Status::zero_area, Region::from_mask(2, 2, 0.01, 0, 0, empty, g_region));
  // The first region is still there.
  UNSIGNED_LONGS_EQUAL(100 * 67, g_region.inside_cells());
}

// The arm reaches a disc of 0.5 m about (0.2, 0.1): the mask asks at the corners of every
// stride × stride block and blocks a block with any corner outside; the test asks the same
// question of every block itself.
TEST(Region, CellsBeyondReachAreBlockedBlockByBlock) {
  auto reaches = [](double x, double y) {
    return (x - 0.2) * (x - 0.2) + (y - 0.1) * (y - 0.1) <= 0.25;
  };
  for (const int stride : {1, 3}) {
    wiper::RegionOptions<double> options;
    options.cells_along_longer_side = 60;
    CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, {}, options, g_region));
    const std::size_t inside = g_region.inside_cells();
    wiper::ReachMaskReport<double> report;
    auto reachable = [&](const Point& p) {
      return reaches(p.x(), p.y()) ? wiper::Status::ok : wiper::Status::unreachable;
    };
    CHECK_EQUAL(wiper::Status::ok,
                wiper::block_unreachable_cells<64>(g_region, reachable, stride, report));
    const auto& grid = g_region.grid();
    std::size_t expected = 0;
    for (int r = 0; r < grid.rows; ++r) {
      for (int c = 0; c < grid.columns; ++c) {
        const int c0 = c / stride * stride;
        const int r0 = r / stride * stride;
        const int c1 = std::min(c0 + stride, grid.columns);
        const int r1 = std::min(r0 + stride, grid.rows);
        bool all = true;
        for (const int cc : {c0, c1}) {
          for (const int rr : {r0, r1}) {
            all =
                all && reaches(grid.origin_x + cc * grid.cell_m, grid.origin_y + rr * grid.cell_m);
          }
        }
        CHECK_EQUAL(all, g_region.cell(c, r) == CellClass::inside);
        expected += all ? 0u : 1u;
      }
    }
    UNSIGNED_LONGS_EQUAL(expected, report.blocked);
    UNSIGNED_LONGS_EQUAL(inside - expected, g_region.inside_cells());
    DOUBLES_EQUAL(static_cast<double>(expected) / static_cast<double>(inside), report.unreachable(),
                  1e-12);
    CHECK(report.any_unreachable);
    CHECK_FALSE(reaches(report.unreachable_at.x(), report.unreachable_at.y()));
    // A blocked cell is not forbidden later by a keep-out's weaker class.
    CHECK_EQUAL(wiper::Status::ok, g_region.forbid(grid.columns - 1, grid.rows - 1));
    CHECK(CellClass::blocked == g_region.cell(grid.columns - 1, grid.rows - 1));
  }
}

TEST(Region, TheReachMaskRefusesBadStridesAndNonFinitePoints) {
  wiper::RegionOptions<double> options;
  options.cells_along_longer_side = 60;
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(kTable, {}, options, g_region));
  wiper::ReachMaskReport<double> report;
  auto ok = [](const Point&) { return wiper::Status::ok; };
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::block_unreachable_cells<64>(g_region, ok, 0, report));
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::block_unreachable_cells<8>(g_region, ok, 1, report));
  auto nan = [](const Point&) { return wiper::Status::non_finite_input; };
  CHECK_EQUAL(wiper::Status::non_finite_input,
              wiper::block_unreachable_cells<64>(g_region, nan, 1, report));
}
