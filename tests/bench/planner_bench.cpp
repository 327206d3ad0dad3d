// The planner's figures (docs/PERFORMANCE.md): the cost of one annealing move evaluated
// incrementally (the sprite's spans against the count raster) against a full recompute of ERR
// (every copy rasterised again into a cleared raster), on 100 × 100 cells with N = 30 copies;
// and the whole plan of the default table (1.2 m × 0.8 m, a 0.25 m × 0.15 m elliptic stroke,
// raster 100, the search ending on its own target). Prints, asserts nothing.
//
//   host:  planner_bench                 (wall clock)
//   QEMU:  scripts/bench                 (-icount shift=0: one ns is one instruction)

#include <array>

#include "algo/planner/wiping_planner.hpp"
#include "bench.hpp"
#include "planner_shapes.hpp"
#include "xorshift.hpp"

namespace {

using Point = wiper::Point2<float>;
// The default table on 100 × 67 cells; 36 rotations × 5 scales of a footprint up to 38 rows.
using Capacity = wiper::PlannerCapacity<10240, 64, 8, 2, 64, 40, 180, 256, 1024>;
using Planner = wiper::WipingPlanner<float, Capacity>;
using Layout = Planner::Layout;

Planner g_planner;
Planner::RegionType g_region;
Planner::Sprites g_sprites;
Layout g_layout;
Planner::Plan g_plan;
wiper::CoverageMap<Capacity::cells> g_map;
wiper::StaticVector<Point, 64> g_hull;
wiper::ConvexFootprintRaster<42> g_raster;

const auto g_stroke = wiper::test::ellipse<float, 48>(-0.125, 0.0, 0.125, 0.075);

void move_cost(wiper::hal::ConsoleStream& out) {
  const auto square = wiper::test::rectangle<float>(0.0, 0.0, 1.0, 1.0);
  wiper::RegionOptions<float> options;
  WIPER_ASSERT(Planner::RegionType::from_polygons(square, {}, options, g_region) ==
               wiper::Status::ok);
  WIPER_ASSERT(g_sprites.build(g_stroke, g_region.grid().cell_m, {}) == wiper::Status::ok);
  WIPER_ASSERT(g_layout.reset(g_region, g_sprites) == wiper::Status::ok);
  wiper::Xorshift32 random = wiper::Xorshift32::from_seed(1);
  WIPER_ASSERT(wiper::add_copies_at_gaps(g_layout, 30, random) == wiper::Status::ok);
  out << "annealing move, " << g_region.grid().columns << " x " << g_region.grid().rows
      << " cells, N = " << static_cast<unsigned>(g_layout.size()) << ", on "
      << wiper::board::info().name << '\n';
  std::int64_t sum = 0;
  wiper::bench::measure(out, "  incremental (delta of the moved copy's spans)", 20'000, [&] {
    const std::size_t i = random.below(static_cast<std::uint32_t>(g_layout.size()));
    const wiper::CopyPlacement to = wiper::neighbour_of(g_layout.copies()[i], g_sprites, 4, random);
    wiper::MoveDelta delta;
    if (g_layout.move_delta(i, to, delta) == wiper::Status::ok && delta.error <= 0) {
      (void)g_layout.move(i, to);
    }
    sum += delta.error;
  });
  std::array<wiper::CopyPlacement, 64> copies{};
  wiper::bench::measure(out, "  full recompute (all copies into a cleared raster)", 200, [&] {
    const std::size_t n = g_layout.size();
    for (std::size_t k = 0; k < n; ++k) {
      copies[k] = g_layout.copies()[k];
    }
    const std::size_t i = random.below(static_cast<std::uint32_t>(n));
    copies[i] = wiper::neighbour_of(copies[i], g_sprites, 4, random);
    if (g_layout.replace(std::span<const wiper::CopyPlacement>(copies.data(), n)) !=
        wiper::Status::ok) {
      copies[i] = g_layout.copies()[i];
    }
    sum += g_layout.map().full_error();
  });
  // The naive baseline of the notes (§6, A0): every copy rasterised exactly from its polygon.
  wiper::bench::measure(out, "  full recompute, exact rasterisation of every copy", 50, [&] {
    WIPER_ASSERT(g_map.reset(g_region) == wiper::Status::ok);
    const auto& grid = g_region.grid();
    for (const wiper::CopyPlacement& copy : g_layout.copies()) {
      const Point anchor(grid.origin_x + grid.cell_m * (static_cast<float>(copy.column) + 0.5f),
                         grid.origin_y + grid.cell_m * (static_cast<float>(copy.row) + 0.5f));
      WIPER_ASSERT(g_sprites.placed_hull(copy.sprite, anchor, g_hull) == wiper::Status::ok);
      const wiper::Status rasterized =
          wiper::rasterize_convex<float, 42>(g_hull.span(), grid, g_raster);
      WIPER_ASSERT(rasterized == wiper::Status::ok);
      WIPER_ASSERT(g_map.add(g_raster) == wiper::Status::ok);
    }
    sum += g_map.full_error();
  });
  wiper::bench::keep(sum);
}

void default_table(wiper::hal::ConsoleStream& out) {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 1.2, 0.8);
  wiper::RegionOptions<float> options;
  WIPER_ASSERT(Planner::RegionType::from_polygons(table, {}, options, g_region) ==
               wiper::Status::ok);
  wiper::PlannerOptions<float> planner;
  const std::uint64_t start = wiper::board::now_ns();
  const wiper::Status status =
      g_planner.plan(g_region, g_stroke, Point(0.0f, 0.0f), planner, g_plan);
  const std::uint64_t elapsed = wiper::board::now_ns() - start;
  const wiper::PlanMetrics& m = g_plan.metrics;
  out << "default table 1.2 x 0.8 m, stroke 0.25 x 0.15 m, raster 100, on "
      << wiper::board::info().name << ": " << wiper::to_string(status) << '\n'
      << "  copies " << static_cast<unsigned>(g_plan.copies.size()) << ", coverage "
      << wiper::hal::Decimal{m.coverage, 4} << ", overlap " << wiper::hal::Decimal{m.overlap, 3}
      << ", spill " << wiper::hal::Decimal{m.spill, 3} << ", ERR " << static_cast<long>(m.err)
      << ", path " << wiper::hal::Decimal{m.path_length_m, 4} << " m, iterations "
      << static_cast<unsigned long>(m.iterations) << '\n'
      << "  whole plan: " << wiper::hal::Decimal{static_cast<double>(elapsed) / 1e6, 5}
      << " ms (QEMU: million instructions)\n"
      << "  whole plan, instructions: " << static_cast<unsigned long long>(elapsed) << '\n';
}

}  // namespace

int main() {
  wiper::board::init();
  wiper::hal::ConsoleStream out(wiper::board::console());
  move_cost(out);
  default_table(out);
  wiper::board::console().flush();
  return 0;
}
