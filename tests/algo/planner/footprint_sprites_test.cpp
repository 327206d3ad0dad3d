#include "algo/planner/footprint_sprites.hpp"

#include <array>
#include <cmath>

#include "planner_shapes.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<float>;
using Sprites = wiper::FootprintSprites<float, 32, 64, 64 * 24, 24>;
using Raster = Sprites::Placed<26>;

Sprites g_sprites;
Raster g_raster;

// Anchor at the stroke's phase-0 point, as the planner does: the hull is off-centre.
std::array<Point, 24> stroke() {
  auto hull = wiper::test::ellipse<float, 24>(-0.125, 0.0, 0.125, 0.075);
  return hull;
}

bool inside_convex(std::span<const Point> hull, double x, double y) {
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i].cast<double>();
    const Eigen::Vector2d b = hull[(i + 1) % hull.size()].cast<double>();
    const double cross = (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
    if (cross < 0.0) {
      return false;
    }
  }
  return true;
}

// Inside with every edge at least `margin` away (a negative margin: within that of the hull).
bool inside_by(std::span<const Point> hull, double x, double y, double margin) {
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d a = hull[i].cast<double>();
    const Eigen::Vector2d b = hull[(i + 1) % hull.size()].cast<double>();
    const double cross = (b.x() - a.x()) * (y - a.y()) - (b.y() - a.y()) * (x - a.x());
    if (cross < margin * (b - a).norm()) {
      return false;
    }
  }
  return true;
}

bool near_or_inside(std::span<const Point> hull, double x, double y) {
  return inside_by(hull, x, y, -1e-6);
}

}  // namespace

TEST_GROUP(FootprintSprites){};

// Whole cells: every inner cell covered whole. By centre: the inner cells are those whose
// centre the placed hull holds (to a micrometre either way).
void check_placed_sprites(wiper::CellCover cover) {
  const auto hull = stroke();
  wiper::SpriteOptions<float> options;
  options.rotations = 12;
  options.scales = 5;
  options.cover = cover;
  CHECK_EQUAL(wiper::Status::ok, g_sprites.build(hull, 0.02f, options));
  UNSIGNED_LONGS_EQUAL(60, g_sprites.size());
  const wiper::GridGeometry<float> grid{0.0f, 0.0f, 0.02f, 40, 30};
  wiper::test::Xorshift32 random{2024u};
  for (int trial = 0; trial < 60; ++trial) {
    const auto id = static_cast<std::uint16_t>(random.below(60));
    const int column = static_cast<int>(random.below(40));
    const int row = static_cast<int>(random.below(30));
    std::int32_t off_grid = -1;
    CHECK_EQUAL(wiper::Status::ok, g_sprites.place(id, column, row, grid, g_raster, off_grid));
    wiper::StaticVector<Point, 32> placed;
    const Point anchor(0.02f * (static_cast<float>(column) + 0.5f),
                       0.02f * (static_cast<float>(row) + 0.5f));
    CHECK_EQUAL(wiper::Status::ok, g_sprites.placed_hull(id, anchor, placed));
    // Every inner cell is covered whole (corners inside, to a micrometre), and counting the
    // inner cells on the grid plus off_grid gives the sprite's total.
    std::int32_t on_grid = 0;
    for (std::size_t k = 0; k < g_raster.rows(); ++k) {
      const int r = g_raster.first_row + static_cast<int>(k);
      UNSIGNED_LONGS_EQUAL(1, g_raster.spans(k).size());  // a convex row: one span
      const wiper::CellSpan inner = g_raster.spans(k)[0];
      for (int c = inner.first; c < inner.end; ++c) {
        if (cover == wiper::CellCover::whole) {
          const double x0 = 0.02 * c + 1e-6;
          const double y0 = 0.02 * r + 1e-6;
          const double x1 = 0.02 * (c + 1) - 1e-6;
          const double y1 = 0.02 * (r + 1) - 1e-6;
          CHECK(inside_convex(placed.span(), x0, y0));
          CHECK(inside_convex(placed.span(), x1, y0));
          CHECK(inside_convex(placed.span(), x1, y1));
          CHECK(inside_convex(placed.span(), x0, y1));
        } else {
          CHECK(near_or_inside(placed.span(), 0.02 * (c + 0.5), 0.02 * (r + 0.5)));
        }
        ++on_grid;
      }
    }
    LONGS_EQUAL(g_sprites.sprite(id).inner_cells, on_grid + off_grid);
    // Every cell whose centre the hull holds is among the touched cells.
    for (int r = 0; r < grid.rows; ++r) {
      for (int c = 0; c < grid.columns; ++c) {
        const double x = 0.02 * (c + 0.5);
        const double y = 0.02 * (r + 0.5);
        if (!inside_convex(placed.span(), x, y)) {
          continue;
        }
        const int k = r - g_raster.first_row;
        CHECK(k >= 0 && k < static_cast<int>(g_raster.outer.size()));
        const auto at = static_cast<std::size_t>(k);
        CHECK(c >= g_raster.outer[at].first && c < g_raster.outer[at].end);
        if (cover == wiper::CellCover::centre && inside_by(placed.span(), x, y, 1e-6)) {
          CHECK(c >= g_raster.spans(at)[0].first && c < g_raster.spans(at)[0].end);
        }
      }
    }
  }
}

TEST(FootprintSprites, PlacedSpritesAreConservativeRastersOfThePlacedHull) {
  check_placed_sprites(wiper::CellCover::whole);
}

TEST(FootprintSprites, PlacedSpritesByCentreHoldTheCellsWhoseCentreTheHullHolds) {
  check_placed_sprites(wiper::CellCover::centre);
}

TEST(FootprintSprites, RotationAndScaleFollowTheirIndices) {
  const auto hull = stroke();
  wiper::SpriteOptions<float> options;
  options.rotations = 4;
  options.scales = 3;
  CHECK_EQUAL(wiper::Status::ok, g_sprites.build(hull, 0.015f, options));
  const auto& quarter = g_sprites.sprite(g_sprites.id(1, 2));
  DOUBLES_EQUAL(1.5707963, static_cast<double>(quarter.rotation_rad), 1e-6);
  DOUBLES_EQUAL(1.3, static_cast<double>(quarter.scale), 1e-6);
  LONGS_EQUAL(1, g_sprites.rotation_of(g_sprites.id(1, 2)));
  LONGS_EQUAL(2, g_sprites.scale_of(g_sprites.id(1, 2)));
  // Area grows with s²: 1.3² / 0.9² ≈ 2.09, within the raster's erosion at the rim.
  const double ratio = static_cast<double>(g_sprites.sprite(g_sprites.id(0, 2)).inner_cells) /
                       g_sprites.sprite(g_sprites.id(0, 0)).inner_cells;
  CHECK(ratio > 1.9 && ratio < 2.4);
}

TEST(FootprintSprites, BadOptionsChangeNothingAndCapacityErrorsLeaveNoSprites) {
  const auto hull = stroke();
  wiper::SpriteOptions<float> options;
  options.rotations = 12;
  CHECK_EQUAL(wiper::Status::ok, g_sprites.build(hull, 0.02f, options));
  UNSIGNED_LONGS_EQUAL(60, g_sprites.size());
  CHECK_EQUAL(wiper::Status::empty_input,
              g_sprites.build(std::span<const Point>(hull.data(), 2), 0.02f, options));
  CHECK_EQUAL(wiper::Status::out_of_range, g_sprites.build(hull, 0.0f, options));
  auto nan_hull = hull;
  nan_hull[3] = Point(NAN, 0.0f);
  CHECK_EQUAL(wiper::Status::non_finite_input, g_sprites.build(nan_hull, 0.02f, options));
  wiper::SpriteOptions<float> inverted = options;
  inverted.min_scale = 1.4f;
  CHECK_EQUAL(wiper::Status::out_of_range, g_sprites.build(hull, 0.02f, inverted));
  wiper::SpriteOptions<float> many = options;
  many.rotations = 64;
  CHECK_EQUAL(wiper::Status::over_capacity, g_sprites.build(hull, 0.02f, many));
  UNSIGNED_LONGS_EQUAL(60, g_sprites.size());  // refused before building: still there
  // More rows than a sprite holds: a cell far smaller than the stroke.
  CHECK_EQUAL(wiper::Status::over_capacity, g_sprites.build(hull, 0.002f, options));
  UNSIGNED_LONGS_EQUAL(0, g_sprites.size());
}
