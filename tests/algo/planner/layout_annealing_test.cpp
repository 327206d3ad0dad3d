#include "algo/planner/layout_annealing.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "algo/planner/footprint_sprites.hpp"
#include "algo/planner/region.hpp"
#include "planner_shapes.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<float>;
using Region = wiper::Region<float, 64, 4, 4096>;
using Sprites = wiper::FootprintSprites<float, 48, 60, 60 * 40, 40>;
using Layout = wiper::CoverageLayout<Sprites, Region, 4096, 64, 42>;
using Annealer = wiper::LayoutAnnealer<Layout, 64>;

Region g_region;
Sprites g_sprites;
Layout g_layout;
Annealer g_annealer;
std::array<wiper::CopyPlacement, 64> g_saved;

const auto g_vase = wiper::test::ellipse<float, 12>(0.55, 0.4, 0.08, 0.08);

// A 1.2 m × 0.8 m table with a vase, on a 40-cell raster (cell 3 cm), and a stroke of
// 0.25 m × 0.15 m anchored at its phase-0 point.
void make_table(bool with_vase) {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 1.2, 0.8);
  const std::array<std::span<const Point>, 1> keep_outs{g_vase};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 60;
  const auto keep_out_list = with_vase ? std::span<const std::span<const Point>>(keep_outs)
                                       : std::span<const std::span<const Point>>();
  WIPER_ASSERT(Region::from_polygons(table, keep_out_list, options, g_region) == wiper::Status::ok);
  const auto stroke = wiper::test::ellipse<float, 24>(-0.125, 0.0, 0.125, 0.075);
  wiper::SpriteOptions<float> sprites;
  sprites.rotations = 12;
  WIPER_ASSERT(g_sprites.build(stroke, g_region.grid().cell_m, sprites) == wiper::Status::ok);
  WIPER_ASSERT(g_layout.reset(g_region, g_sprites) == wiper::Status::ok);
}

// The unit disk covered by 7 disks of radius 0.5·(1 + ε): the optimum (one in the centre,
// six around it) covers it exactly at ε = 0. ε = 0.2 leaves room for the conservative raster
// (a rim cell counts only when covered whole) and for ERR's price on spill.
void make_disk() {
  const auto disk = wiper::test::ellipse<float, 48>(0.0, 0.0, 1.0, 1.0);
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 60;
  WIPER_ASSERT(Region::from_polygons(disk, {}, options, g_region) == wiper::Status::ok);
  const auto small = wiper::test::ellipse<float, 48>(0.0, 0.0, 0.6, 0.6);
  wiper::SpriteOptions<float> fixed;
  fixed.rotations = 1;
  fixed.scales = 1;
  fixed.min_scale = 1.0f;
  fixed.max_scale = 1.0f;
  WIPER_ASSERT(g_sprites.build(small, g_region.grid().cell_m, fixed) == wiper::Status::ok);
  WIPER_ASSERT(g_layout.reset(g_region, g_sprites) == wiper::Status::ok);
}

// The count raster from scratch, to hold the incremental one against.
bool layout_is_consistent() {
  return g_layout.map().full_counts() == g_layout.map().counts() &&
         g_layout.map().full_error() == g_layout.map().error();
}

bool no_copy_touches_the_vase() {
  for (const wiper::CopyPlacement& copy : g_layout.copies()) {
    wiper::StaticVector<Point, 48> hull;
    const auto& grid = g_region.grid();
    const Point anchor(grid.origin_x + grid.cell_m * (static_cast<float>(copy.column) + 0.5f),
                       grid.origin_y + grid.cell_m * (static_cast<float>(copy.row) + 0.5f));
    WIPER_ASSERT(g_sprites.placed_hull(copy.sprite, anchor, hull) == wiper::Status::ok);
    if (wiper::test::Geometry::touch(std::span<const Point>(hull.span()),
                                     std::span<const Point>(g_vase), 0.002)) {
      return false;
    }
  }
  return true;
}

bool stop_at_once(void* calls, const wiper::SearchProgress&) {
  ++*static_cast<int*>(calls);
  return false;
}

// The same budgets on host and target: the same layouts come out of both.
constexpr std::uint64_t kIterations = 200000;
constexpr std::uint64_t kDiskIterations = 50000;

}  // namespace

TEST_GROUP(LayoutAnnealing){};

TEST(LayoutAnnealing, SevenDisksOfHalfTheRadiusCoverTheUnitDisk) {
  make_disk();
  wiper::LayoutSearchOptions options;
  options.fixed_copies = 7;
  options.coverage_target = 1.0;
  options.iterations = kDiskIterations;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  UNSIGNED_LONGS_EQUAL(7, g_layout.size());
  DOUBLES_EQUAL(1.0, g_layout.coverage(), 0.0);
  CHECK(report.reached_target);
  CHECK(layout_is_consistent());
}

TEST(LayoutAnnealing, TheSearchFindsACountReachingTheTargetAndKeepsClearOfTheVase) {
  make_table(true);
  wiper::LayoutSearchOptions options;
  options.iterations = kIterations;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  CHECK(report.reached_target);
  CHECK(g_layout.required_coverage() >= options.coverage_target);
  // At least the area bound: no copy covers more than the largest sprite's cells.
  const std::int64_t bound = g_layout.counts().inside / g_sprites.largest_inner_cells();
  CHECK(static_cast<std::int64_t>(g_layout.size()) >= bound);
  CHECK(report.keep_out_rejections > 0);  // the vase was in the way and was respected
  CHECK(no_copy_touches_the_vase());
  CHECK(layout_is_consistent());
}

// No bound on the moves: the search ends on its own once N is found and polished, and the
// polish is exactly polish_moves_per_copy per copy of the N found (this footprint is under the
// reference size, so unscaled).
TEST(LayoutAnnealing, WithoutABoundTheSearchEndsOnceNIsFoundAndPolished) {
  make_table(false);
  CHECK(g_sprites.largest_inner_cells() <= wiper::kReferenceFootprintCells);
  wiper::LayoutSearchOptions options;
  options.polish_moves_per_copy = 3000;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  CHECK(report.reached_target);
  CHECK_FALSE(report.stopped);
  const std::uint64_t polish = 3000u * g_layout.size();
  CHECK(report.iterations > polish);
  // Every stage before the polish is moves_per_copy per copy of a count no larger than the
  // capacity: the stages bound the N search's moves.
  CHECK(report.iterations - polish <= (report.stages - 1) * 400u * 64u);
  // A bound below that ends the search there, with the same seed's moves up to it.
  wiper::LayoutSearchOptions bounded = options;
  bounded.iterations = report.iterations / 2;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, bounded, report));
  UNSIGNED_LONGS_EQUAL(bounded.iterations, report.iterations);
}

// Copies cannot reach the target (the capacity is below the area bound): the N search gives up
// after stalled_stages stages that cover nothing more, polishes, and ends on its own.
TEST(LayoutAnnealing, ASearchThatCannotReachTheTargetEndsOnItsOwn) {
  make_table(false);
  using Small = wiper::LayoutAnnealer<Layout, 4>;
  static Small small;
  wiper::LayoutSearchOptions options;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, small.run(g_layout, options, report));
  CHECK_FALSE(report.reached_target);
  CHECK_FALSE(report.stopped);
  UNSIGNED_LONGS_EQUAL(4, g_layout.size());
  CHECK(layout_is_consistent());
}

double spill_of_layout() {
  return static_cast<double>(g_layout.counts().outside_covers) /
         static_cast<double>(g_layout.counts().inside);
}

// The spill limit, each search from an empty layout: without one, the N found and its spill; a
// limit below that spill is kept by the N found or by copies added, one a stage, to at most a
// quarter more and one, with the coverage target; a limit no layout keeps (none at all) leaves the
// N found, as without one. (tools.wipe_plan shows copies added on a desk.)
TEST(LayoutAnnealing, ASpillLimitAddsCopiesUntilItHoldsOrTheNFoundStands) {
  make_table(false);
  wiper::LayoutSearchOptions options;
  options.spill_limit = 1.0;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  CHECK(report.reached_target);
  UNSIGNED_LONGS_EQUAL(0, report.spill_copies);
  const std::size_t found = g_layout.size();
  const double free_spill = spill_of_layout();
  const std::uint64_t free_iterations = report.iterations;
  CHECK(free_spill > 0.02);  // the stroke is large for the table: its edge copies spill

  std::size_t added = 0;
  for (const double share : {0.9, 0.8, 0.7}) {
    CHECK_EQUAL(wiper::Status::ok, g_layout.replace({}));
    options.spill_limit = share * free_spill;
    CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
    CHECK(report.reached_target);
    CHECK(g_layout.required_coverage() >= options.coverage_target);
    CHECK(layout_is_consistent());
    if (spill_of_layout() <= options.spill_limit) {
      UNSIGNED_LONGS_EQUAL(found + report.spill_copies, g_layout.size());
      CHECK(g_layout.size() <= found + found / 4 + 1);
      added += report.spill_copies;
    } else {  // not within reach: the N found stands
      UNSIGNED_LONGS_EQUAL(0, report.spill_copies);
      UNSIGNED_LONGS_EQUAL(found, g_layout.size());
    }
    LONGS_EQUAL(5, g_layout.map().weights().outside);  // the spill stages' weight undone
  }
  CHECK(added > 0);  // some limit took more copies

  // Stopped by the move bound inside a spill stage: the polished N, with its own weights.
  CHECK_EQUAL(wiper::Status::ok, g_layout.replace({}));
  options.spill_limit = 0.0;
  options.iterations = free_iterations + 100;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  UNSIGNED_LONGS_EQUAL(free_iterations + 100, report.iterations);
  UNSIGNED_LONGS_EQUAL(found, g_layout.size());
  LONGS_EQUAL(5, g_layout.map().weights().outside);
  CHECK(layout_is_consistent());
  options.iterations = wiper::kUnboundedIterations;

  CHECK_EQUAL(wiper::Status::ok, g_layout.replace({}));
  options.spill_limit = 0.0;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  CHECK(report.reached_target);
  UNSIGNED_LONGS_EQUAL(0, report.spill_copies);
  UNSIGNED_LONGS_EQUAL(found, g_layout.size());
  CHECK(layout_is_consistent());
}

TEST(LayoutAnnealing, TheSameSeedGivesTheSameLayoutAndAnotherSeedAnother) {
  make_table(false);
  wiper::LayoutSearchOptions options;
  options.iterations = kIterations / 4;
  options.seed = 7;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  const std::size_t n = g_layout.size();
  for (std::size_t i = 0; i < n; ++i) {
    g_saved[i] = g_layout.copies()[i];
  }
  CHECK_EQUAL(wiper::Status::ok, g_layout.replace({}));
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  UNSIGNED_LONGS_EQUAL(n, g_layout.size());
  bool same = true;
  for (std::size_t i = 0; i < n; ++i) {
    same = same && g_saved[i] == g_layout.copies()[i];
  }
  CHECK(same);
  options.seed = 8;
  CHECK_EQUAL(wiper::Status::ok, g_layout.replace({}));
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  bool differs = g_layout.size() != n;
  for (std::size_t i = 0; i < n && !differs; ++i) {
    differs = !(g_saved[i] == g_layout.copies()[i]);
  }
  CHECK(differs);
}

TEST(LayoutAnnealing, MetricsDoNotDependOnTheOrderOfTheCopies) {
  make_table(true);
  wiper::LayoutSearchOptions options;
  options.iterations = kIterations / 4;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  const wiper::CoverageCounts counts = g_layout.counts();
  const std::int64_t error = g_layout.error();
  const std::size_t n = g_layout.size();
  wiper::test::Xorshift32 random{99u};
  for (int round = 0; round < 5; ++round) {
    for (std::size_t i = 0; i < n; ++i) {
      g_saved[i] = g_layout.copies()[i];
    }
    for (std::size_t i = n - 1; i > 0; --i) {  // Fisher-Yates
      const std::size_t j = random.below(static_cast<std::uint32_t>(i + 1));
      const wiper::CopyPlacement t = g_saved[i];
      g_saved[i] = g_saved[j];
      g_saved[j] = t;
    }
    CHECK_EQUAL(wiper::Status::ok,
                g_layout.replace(std::span<const wiper::CopyPlacement>(g_saved.data(), n)));
    CHECK(g_layout.counts() == counts);
    LONGS_EQUAL(error, g_layout.error());
  }
}

TEST(LayoutAnnealing, AMoveChangesTheErrorByWhatItsDeltaPredicted) {
  make_table(true);
  wiper::test::Xorshift32 random{5u};
  CHECK_EQUAL(wiper::Status::ok, wiper::add_copies_at_gaps(g_layout, 30, random));
  int moved = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const std::size_t i = random.below(static_cast<std::uint32_t>(g_layout.size()));
    const wiper::CopyPlacement to = wiper::neighbour_of(g_layout.copies()[i], g_sprites, 4, random);
    wiper::MoveDelta delta;
    const wiper::Status tested = g_layout.move_delta(i, to, delta);
    const std::int64_t before = g_layout.error();
    const auto required_uncovered = [] {
      return g_layout.counts().uncovered - g_layout.counts().uncovered_next_to_keep_out;
    };
    const std::int64_t uncovered = required_uncovered();
    CHECK_EQUAL(tested, g_layout.move(i, to));
    if (tested == wiper::Status::ok) {
      LONGS_EQUAL(before + delta.error, g_layout.error());
      LONGS_EQUAL(uncovered + delta.uncovered, required_uncovered());
      ++moved;
    } else {
      LONGS_EQUAL(before, g_layout.error());
    }
  }
  CHECK(moved > 1000);
  CHECK(layout_is_consistent());
  CHECK(no_copy_touches_the_vase());
}

TEST(LayoutAnnealing, StoppedAtOnceTheBestSoFarIsStillAValidLayout) {
  make_table(true);
  int calls = 0;
  wiper::LayoutSearchOptions options;
  options.iterations = kIterations;
  options.progress_interval = 100;
  options.progress = stop_at_once;
  options.progress_context = &calls;
  wiper::LayoutSearchReport report;
  CHECK_EQUAL(wiper::Status::ok, g_annealer.run(g_layout, options, report));
  LONGS_EQUAL(1, calls);
  CHECK(report.stopped);
  UNSIGNED_LONGS_EQUAL(100, report.iterations);
  CHECK(g_layout.size() > 0);
  CHECK(layout_is_consistent());
  CHECK(no_copy_touches_the_vase());
}

TEST(LayoutAnnealing, BadOptionsAreRefusedAndTheLayoutIsUntouched) {
  make_table(false);
  wiper::LayoutSearchReport report;
  wiper::LayoutSearchOptions options;
  options.coverage_target = 0.0;
  CHECK_EQUAL(wiper::Status::out_of_range, g_annealer.run(g_layout, options, report));
  options.coverage_target = 1.5;
  CHECK_EQUAL(wiper::Status::out_of_range, g_annealer.run(g_layout, options, report));
  options.coverage_target = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, g_annealer.run(g_layout, options, report));
  options = wiper::LayoutSearchOptions{};
  options.iterations = 0;
  CHECK_EQUAL(wiper::Status::out_of_range, g_annealer.run(g_layout, options, report));
  options = wiper::LayoutSearchOptions{};
  options.initial_temperature = -1.0f;
  CHECK_EQUAL(wiper::Status::out_of_range, g_annealer.run(g_layout, options, report));
  options = wiper::LayoutSearchOptions{};
  options.spill_limit = -0.1;
  CHECK_EQUAL(wiper::Status::out_of_range, g_annealer.run(g_layout, options, report));
  options.spill_limit = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, g_annealer.run(g_layout, options, report));
  options = wiper::LayoutSearchOptions{};
  options.fixed_copies = 65;
  CHECK_EQUAL(wiper::Status::over_capacity, g_annealer.run(g_layout, options, report));
  UNSIGNED_LONGS_EQUAL(0, g_layout.size());
}
