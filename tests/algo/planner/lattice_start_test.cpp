#include "algo/planner/lattice_start.hpp"

#include <array>
#include <cmath>

#include "algo/planner/footprint_sprites.hpp"
#include "algo/planner/region.hpp"
#include "planner_shapes.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<float>;
// Capacities for the 60 × 40 raster below (and small: the target's RAM holds these tests).
using Region = wiper::Region<float, 8, 1, 2400>;
using Sprites = wiper::FootprintSprites<float, 48, 60, 60 * 24, 40>;
using Layout = wiper::CoverageLayout<Sprites, Region, 2400, 128, 42>;
using Start = wiper::LatticeStart<Layout, 128, 40 * 40>;

Region g_region;
Sprites g_sprites;
Layout g_layout;
Start g_start;
std::array<std::uint32_t, 40 * 40 / 32> g_classes;
wiper::StaticVector<wiper::CopyPlacement, 128> g_best;

void build_sprites(std::span<const Point> hull, float cell_m, int rotations, int scales) {
  wiper::SpriteOptions<float> options;
  options.rotations = rotations;
  options.scales = scales;
  if (scales == 1) {  // the footprint as given
    options.min_scale = 1.0f;
    options.max_scale = 1.0f;
  }
  WIPER_ASSERT(g_sprites.build(hull, cell_m, options) == wiper::Status::ok);
}

bool sprite_has(std::uint16_t id, int column, int row) {
  const auto& sprite = g_sprites.sprite(id);
  const int k = row - sprite.first_row;
  if (k < 0 || k >= sprite.rows) {
    return false;
  }
  for (const wiper::CellSpan& inner : g_sprites.spans(id, static_cast<std::uint16_t>(k))) {
    if (column >= inner.first && column < inner.end) {
      return true;
    }
  }
  return false;
}

// Brute force: every cell of one period of the lattice is a cell of some translate of the
// sprite by i·(dx, 0) + j·(ox, dy).
bool covers_by_brute_force(std::uint16_t id, int dx, int ox, int dy) {
  for (int row = 0; row < dy; ++row) {
    for (int column = 0; column < dx; ++column) {
      bool covered = false;
      for (int j = -45; j <= 45 && !covered; ++j) {
        for (int i = -90; i <= 90 && !covered; ++i) {
          covered = sprite_has(id, column - i * dx - j * ox, row - j * dy);
        }
      }
      if (!covered) {
        return false;
      }
    }
  }
  return true;
}

// A 1.2 m × 0.8 m table on 60 × 40 cells and the sprites of an off-centre ellipse stroke.
void make_plain_table() {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 1.2, 0.8);
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 60;
  WIPER_ASSERT(Region::from_polygons(table, {}, options, g_region) == wiper::Status::ok);
  const auto stroke = wiper::test::ellipse<float, 24>(-0.125, 0.0, 0.125, 0.075);
  build_sprites(stroke, g_region.grid().cell_m, 12, 5);
}

}  // namespace

TEST_GROUP(LatticeStart){};

// Random lattices over the sprites of an off-centre ellipse: the class count says what the
// brute force says.
TEST(LatticeStart, TheCoveringTestAgreesWithBruteForce) {
  const auto stroke = wiper::test::ellipse<float, 24>(-0.125, 0.0, 0.125, 0.075);
  build_sprites(stroke, 0.02f, 12, 1);
  wiper::test::Xorshift32 random{77u};
  int covering = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const auto id = static_cast<std::uint16_t>(random.below(12));
    const int dx = 1 + static_cast<int>(random.below(14));
    const int dy = 1 + static_cast<int>(random.below(10));
    const int ox = static_cast<int>(random.below(static_cast<std::uint32_t>(dx)));
    const bool fast =
        wiper::lattice_covers(g_sprites, id, dx, ox, dy, std::span<std::uint32_t>(g_classes));
    CHECK_EQUAL(covers_by_brute_force(id, dx, ox, dy), fast);
    covering += fast ? 1 : 0;
  }
  CHECK(covering > 30);  // both answers were asked
  CHECK(covering < 270);
}

// A square footprint of 10 × 10 whole cells (its sides half a millimetre past the cells'
// boundaries) tiles the plane: its densest lattice has 100 cells per copy, no better is
// possible (a copy covers 100), and the brute force confirms it covers.
TEST(LatticeStart, ASquareTilesThePlane) {
  const auto square = wiper::test::rectangle<float>(-0.0905, -0.0905, 0.1105, 0.1105);
  build_sprites(square, 0.02f, 1, 1);
  UNSIGNED_LONGS_EQUAL(100, g_sprites.sprite(0).inner_cells);
  const wiper::CellLattice lattice =
      wiper::densest_lattice(g_sprites, std::span<std::uint32_t>(g_classes));
  LONGS_EQUAL(100, lattice.cells_per_copy());
  CHECK(covers_by_brute_force(lattice.sprite, lattice.dx, lattice.ox, lattice.dy));
}

// A disc: the densest lattice covers (brute force) and reaches at least 70 % of the disc's
// cells per copy (the hexagonal covering's 82.7 %, less the raster's steps), where the square
// lattice of the inscribed square reaches 2/π = 64 %.
TEST(LatticeStart, ADiscGetsANearHexagonalCovering) {
  const auto disc = wiper::test::ellipse<float, 48>(0.0, 0.0, 0.15, 0.15);
  build_sprites(disc, 0.01f, 1, 1);
  const wiper::CellLattice lattice =
      wiper::densest_lattice(g_sprites, std::span<std::uint32_t>(g_classes));
  CHECK(covers_by_brute_force(lattice.sprite, lattice.dx, lattice.ox, lattice.dy));
  const double disc_cells = 3.14159265 * 15.0 * 15.0;
  CHECK(static_cast<double>(lattice.cells_per_copy()) >= 0.70 * disc_cells);
  CHECK(lattice.ox != 0);  // staggered
}

// On a plain table the lattice along the grid is exact: every inside cell is covered, and
// no copy is there for nothing (each covers a cell no other does... at the time it was laid).
TEST(LatticeStart, ThePlainTableIsCoveredWholeFromTheStart) {
  make_plain_table();
  WIPER_ASSERT(g_layout.reset(g_region, g_sprites) == wiper::Status::ok);
  CHECK_EQUAL(wiper::Status::ok, g_start.lay(g_layout, g_best));
  LONGS_EQUAL(0, g_layout.counts().uncovered);
  // No more copies than the lattice's own over the grid grown by a copy's reach.
  const auto& grid = g_region.grid();
  const double reach = g_sprites.reach_cells();
  const double grown = (grid.columns + 2.0 * reach) * (grid.rows + 2.0 * reach);
  CHECK(static_cast<double>(g_layout.size()) <=
        grown / static_cast<double>(g_start.lattice().cells_per_copy()));
  CHECK(g_layout.map().full_counts() == g_layout.map().counts());
}

// A capacity below what the lattice needs: no start (the annealer then starts from gaps).
TEST(LatticeStart, ALatticeBeyondTheCapacityLeavesTheLayoutEmpty) {
  make_plain_table();
  using SmallLayout = wiper::CoverageLayout<Sprites, Region, 2400, 8, 42>;
  static SmallLayout small_layout;
  static wiper::LatticeStart<SmallLayout, 8, 40 * 40> small_start;
  WIPER_ASSERT(small_layout.reset(g_region, g_sprites) == wiper::Status::ok);
  static wiper::StaticVector<wiper::CopyPlacement, 8> small_best;
  CHECK_EQUAL(wiper::Status::ok, small_start.lay(small_layout, small_best));
  UNSIGNED_LONGS_EQUAL(0, small_layout.size());
}
