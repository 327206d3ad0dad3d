#include <array>
#include <cmath>
#include <limits>

#include "algo/planner/coverage_layout.hpp"
#include "algo/planner/footprint_sprites.hpp"
#include "algo/planner/region.hpp"
#include "planner_shapes.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<float>;
using Region = wiper::Region<float, 8, 1, 1024>;
using Sprites = wiper::FootprintSprites<float, 32, 18, 18 * 20, 20, 18 * 40, 40>;
using Layout = wiper::CoverageLayout<Sprites, Region, 1024, 12, 32>;

Region g_region;
Sprites g_sprites;
Layout g_layout;

// A loop of 0.12 m × 0.08 m anchored at its phase-0 point, swept by a 1.5 cm disc: an elliptic
// ring, its middle unwiped.
const auto g_path = wiper::test::ellipse<float, 32>(-0.06, 0.0, 0.06, 0.04);
constexpr float kRadius = 0.015f;
constexpr double kRadiusD = 0.015;  // the same, for the oracle in double

double distance_to_path(const Point& p, float scale, float cosine, float sine) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g_path.size(); ++i) {
    auto turned = [&](const Point& q) {
      return Eigen::Vector2d(scale * (cosine * q.x() - sine * q.y()),
                             scale * (sine * q.x() + cosine * q.y()));
    };
    const Eigen::Vector2d a = turned(g_path[i]);
    const Eigen::Vector2d b = turned(g_path[(i + 1) % g_path.size()]);
    const Eigen::Vector2d ab = b - a;
    const Eigen::Vector2d pd = p.cast<double>();
    const double t = std::fmin(1.0, std::fmax(0.0, (pd - a).dot(ab) / ab.squaredNorm()));
    best = std::fmin(best, (a + t * ab - pd).norm());
  }
  return best;
}

void build(wiper::CellCover cover) {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 0.5, 0.3);
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 40;
  options.cover = cover;
  WIPER_ASSERT(Region::from_polygons(table, {}, options, g_region) == wiper::Status::ok);
  wiper::SpriteOptions<float> sprites;
  sprites.rotations = 6;
  sprites.scales = 3;
  sprites.cover = cover;
  const auto outline = wiper::test::ellipse<float, 16>(-0.06, 0.0, 0.062, 0.042);
  WIPER_ASSERT(g_sprites.build_swept(g_path, kRadius, outline, g_region.grid().cell_m, sprites) ==
               wiper::Status::ok);
  WIPER_ASSERT(g_layout.reset(g_region, g_sprites) == wiper::Status::ok);
}

}  // namespace

TEST_GROUP(SweptSprites){};

// Each sprite by centre: the cells whose centre (relative to the anchor) lies within the
// radius of the scaled, turned path — the radius not scaled.
TEST(SweptSprites, ASpriteWipesTheCellsWithinTheToolsRadiusOfItsPath) {
  build(wiper::CellCover::centre);
  CHECK(g_sprites.swept());
  DOUBLES_EQUAL(kRadius, g_sprites.outline_margin(), 0.0);
  UNSIGNED_LONGS_EQUAL(18, g_sprites.size());
  const float cell = g_region.grid().cell_m;
  bool some_row_split = false;
  for (std::uint16_t id = 0; id < g_sprites.size(); ++id) {
    const auto& sprite = g_sprites.sprite(id);
    long cells = 0;
    for (int dr = -20; dr <= 20; ++dr) {
      for (int dc = -20; dc <= 20; ++dc) {
        const double d =
            distance_to_path(Point(cell * static_cast<float>(dc), cell * static_cast<float>(dr)),
                             sprite.scale, sprite.cosine, sprite.sine);
        const int k = dr - sprite.first_row;
        bool wiped = false;
        if (k >= 0 && k < sprite.rows) {
          for (const wiper::CellSpan& s : g_sprites.spans(id, static_cast<std::uint16_t>(k))) {
            wiped = wiped || (dc >= s.first && dc < s.end);
          }
          some_row_split =
              some_row_split || g_sprites.spans(id, static_cast<std::uint16_t>(k)).size() > 1;
        }
        if (std::fabs(d - kRadiusD) > 1e-5) {
          CHECK_EQUAL(d < kRadiusD, wiped);
        }
        cells += wiped ? 1 : 0;
      }
    }
    LONGS_EQUAL(sprite.inner_cells, cells);
  }
  CHECK(some_row_split);  // the ring's rows through its middle hold two spans
}

// Random moves of swept copies: the move delta is the change move() makes, the error kept is
// the error from scratch, and removing every copy leaves no cover.
TEST(SweptSprites, MovesOfNonConvexCopiesKeepTheMapExact) {
  build(wiper::CellCover::centre);
  wiper::test::Xorshift32 random{31u};
  const auto& grid = g_region.grid();
  auto placement = [&]() {
    const int column = static_cast<int>(random.below(static_cast<std::uint32_t>(grid.columns + 8)));
    const int row = static_cast<int>(random.below(static_cast<std::uint32_t>(grid.rows + 8)));
    const auto sprite =
        static_cast<std::uint16_t>(random.below(static_cast<std::uint32_t>(g_sprites.size())));
    return wiper::CopyPlacement{static_cast<std::int16_t>(column - 4),
                                static_cast<std::int16_t>(row - 4), sprite};
  };
  for (int i = 0; i < 10; ++i) {
    CHECK_EQUAL(wiper::Status::ok, g_layout.add(placement()));
  }
  for (int trial = 0; trial < 400; ++trial) {
    const std::size_t i = random.below(10);
    wiper::CopyPlacement to = g_layout.copies()[i];
    if (trial % 3 == 0) {
      to = placement();
    } else {  // a small step, mostly overlapping itself
      to.column = static_cast<std::int16_t>(to.column + static_cast<int>(random.below(3)) - 1);
      to.row = static_cast<std::int16_t>(to.row + static_cast<int>(random.below(3)) - 1);
      to.sprite =
          static_cast<std::uint16_t>(random.below(static_cast<std::uint32_t>(g_sprites.size())));
    }
    wiper::MoveDelta delta{};
    if (g_layout.move_delta(i, to, delta) != wiper::Status::ok) {
      continue;  // off the sprites' reach
    }
    const std::int64_t before = g_layout.error();
    const std::int64_t uncovered = g_layout.counts().uncovered;
    CHECK_EQUAL(wiper::Status::ok, g_layout.move(i, to));
    LONGS_EQUAL(before + delta.error, g_layout.error());
    LONGS_EQUAL(uncovered + delta.uncovered, g_layout.counts().uncovered);
    LONGS_EQUAL(g_layout.map().full_error(), g_layout.map().error());
  }
  while (g_layout.size() > 0) {
    CHECK_EQUAL(wiper::Status::ok, g_layout.remove(0));
  }
  LONGS_EQUAL(0, g_layout.map().counts().extra);
  LONGS_EQUAL(0, g_layout.map().counts().outside_covers);
  LONGS_EQUAL(g_layout.map().counts().inside, g_layout.map().counts().uncovered);
}

namespace {

Sprites g_path_sprites;

// The path sprites of the ring (its centre line) on the layout, `overhang` cells allowed off
// the table, the tool reaching `reach` from its path; `keep_out` a square of 1 cm at (x, y).
void build_with_path(int overhang, float reach, bool keep_out, double x = 0.0, double y = 0.0) {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 0.5, 0.3);
  const auto square = wiper::test::rectangle<float>(x - 0.005, y - 0.005, x + 0.005, y + 0.005);
  const std::array<std::span<const Point>, 1> keep_outs{square};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 40;
  options.cover_with_keep_outs = wiper::CellCover::centre;
  WIPER_ASSERT(Region::from_polygons(table,
                                     keep_out ? std::span<const std::span<const Point>>(keep_outs)
                                              : std::span<const std::span<const Point>>(),
                                     options, g_region) == wiper::Status::ok);
  wiper::SpriteOptions<float> sprites;
  sprites.rotations = 6;
  sprites.scales = 3;
  const auto outline = wiper::test::ellipse<float, 16>(-0.06, 0.0, 0.062, 0.042);
  const float cell = g_region.grid().cell_m;
  WIPER_ASSERT(g_sprites.build_swept(g_path, kRadius, outline, cell, sprites) == wiper::Status::ok);
  WIPER_ASSERT(g_path_sprites.build_swept(g_path, cell * 0.7071f, outline, cell, sprites) ==
               wiper::Status::ok);
  WIPER_ASSERT(g_layout.reset(g_region, g_sprites) == wiper::Status::ok);
  g_layout.set_path_sprites(&g_path_sprites, overhang, reach);
}

}  // namespace

// The tool's path stays on the table (but for the overhang allowed): the table's edge bounds
// what a swept copy spills.
TEST(SweptSprites, APathLeavingTheTableIsRefused) {
  build_with_path(0, kRadius, false);
  const std::uint16_t id = g_sprites.id(0, 0);    // unturned, scale 0.9: the anchor its right end
  const wiper::CopyPlacement inside{38, 12, id};  // x = 0.48: the path within the table
  const wiper::CopyPlacement over{41, 12, id};    // x = 0.52: its right end off the table
  CHECK(!g_layout.path_off_table(inside));
  CHECK(g_layout.path_off_table(over));
  CHECK_EQUAL(wiper::Status::ok, g_layout.add(inside));
  CHECK_EQUAL(wiper::Status::keep_out_contact, g_layout.add(over));
  wiper::MoveDelta delta{};
  CHECK_EQUAL(wiper::Status::keep_out_contact, g_layout.move_delta(0, over, delta));
  CHECK_EQUAL(wiper::Status::keep_out_contact, g_layout.move(0, over));
  UNSIGNED_LONGS_EQUAL(1, g_layout.size());
  build_with_path(3, kRadius, false);  // 3.75 cm allowed off
  CHECK(!g_layout.path_off_table(over));
  CHECK_EQUAL(wiper::Status::ok, g_layout.add(over));
}

// The exact keep-out test on the path: a loop may pass round a cup in its middle, as long as
// the tool (its reach from the path) keeps clear; the path's hull would refuse it.
TEST(SweptSprites, ALoopMayPassRoundAKeepOut) {
  // The ring of sprite id(0, 0) anchored at cell (24, 12): its loop's middle at about
  // (0.252, 0.156), 3.1 cm from the path at the narrowest.
  build_with_path(0, 0.025f, true, 0.252, 0.156);
  const std::uint16_t id = g_sprites.id(0, 0);
  const wiper::CopyPlacement round_it{24, 12, id};
  CHECK_EQUAL(wiper::Status::ok, g_layout.add(round_it));
  build_with_path(0, 0.035f, true, 0.252, 0.156);  // a tool reaching 3.5 cm: it would touch
  CHECK_EQUAL(wiper::Status::keep_out_contact, g_layout.add(round_it));
}

TEST(SweptSprites, BadInputIsRefused) {
  build(wiper::CellCover::centre);
  const auto outline = wiper::test::ellipse<float, 16>(-0.06, 0.0, 0.062, 0.042);
  wiper::SpriteOptions<float> few;
  few.rotations = 6;
  few.scales = 3;
  CHECK_EQUAL(wiper::Status::empty_input, g_sprites.build_swept({}, kRadius, outline, 0.01f, few));
  CHECK_EQUAL(wiper::Status::out_of_range,
              g_sprites.build_swept(g_path, 0.0f, outline, 0.01f, few));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              g_sprites.build_swept(g_path, NAN, outline, 0.01f, few));
  std::array<Point, 3> bad{Point(0.0f, 0.0f), Point(INFINITY, 0.0f), Point(0.0f, 0.01f)};
  CHECK_EQUAL(wiper::Status::non_finite_input,
              g_sprites.build_swept(bad, kRadius, outline, 0.01f, few));
  CHECK_EQUAL(wiper::Status::empty_input,
              g_sprites.build_swept(g_path, kRadius, std::span<const Point>{}, 0.01f, few));
  // 36 × 5 sprites: more than the 18 it holds. Refusals change nothing.
  CHECK_EQUAL(wiper::Status::over_capacity, g_sprites.build_swept(g_path, kRadius, outline, 0.01f,
                                                                  wiper::SpriteOptions<float>{}));
  UNSIGNED_LONGS_EQUAL(18, g_sprites.size());
  // A span pool too small for the rings: no sprites.
  static wiper::FootprintSprites<float, 32, 18, 18 * 20, 20, 96, 40> small;
  CHECK_EQUAL(wiper::Status::over_capacity,
              small.build_swept(g_path, kRadius, outline, 0.01f, few));
  UNSIGNED_LONGS_EQUAL(0, small.size());
}
