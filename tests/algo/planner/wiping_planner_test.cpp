#include "algo/planner/wiping_planner.hpp"

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "planner_shapes.hpp"
#include "unit_test.hpp"

namespace {

using Point = wiper::Point2<float>;
// Small enough for a test image on the board: 2 048 cells, 48 copies, 12 × 5 sprites.
// Entries at 12 phases.
using Capacity = wiper::PlannerCapacity<2048, 48, 16, 4, 32, 24, 60, 256, 1024, 12>;
using Planner = wiper::WipingPlanner<float, Capacity>;

Planner g_planner;
Planner::RegionType g_region;
Planner::Plan g_plan;

const auto g_vase = wiper::test::ellipse<float, 10>(0.42, 0.3, 0.07, 0.07);
const auto g_stroke = wiper::test::ellipse<float, 24>(0.0, 0.0, 0.1, 0.06);
// The tool's path along it at 12 phases, from the anchor (0.1, 0).
const auto g_stroke_path = wiper::test::ellipse<float, 12>(0.0, 0.0, 0.1, 0.06);

// 0.8 m × 0.6 m with a vase, 40 cells along (2 cm).
void make_table() {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 0.8, 0.6);
  const std::array<std::span<const Point>, 1> keep_outs{g_vase};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 40;
  WIPER_ASSERT(Planner::RegionType::from_polygons(table, keep_outs, options, g_region) ==
               wiper::Status::ok);
}

wiper::PlannerOptions<float> options_with_seed(std::uint32_t seed) {
  wiper::PlannerOptions<float> options;
  options.sprites.rotations = 12;
  options.search.iterations = 150000;
  options.search.seed = seed;
  options.has_start = true;
  options.start = Point(0.05f, 0.05f);
  return options;
}

// The same with entries at the stroke path's 12 phases and an end point.
wiper::PlannerOptions<float> entering(std::uint32_t seed, const Point& end) {
  wiper::PlannerOptions<float> options = options_with_seed(seed);
  options.stroke_path = g_stroke_path;
  options.has_end = true;
  options.end = end;
  return options;
}

// FNV-1a over everything the plan says, bit for bit.
std::uint32_t digest(const Planner::Plan& plan) {
  std::uint32_t hash = 2166136261u;
  auto mix = [&hash](std::uint32_t word) {
    for (int byte = 0; byte < 4; ++byte) {
      hash = (hash ^ ((word >> (8 * byte)) & 0xFFu)) * 16777619u;
    }
  };
  for (const auto& copy : plan.copies) {
    mix(static_cast<std::uint32_t>(copy.cell.column) << 16 |
        static_cast<std::uint16_t>(copy.cell.row));
    mix(copy.cell.sprite);
    mix(std::bit_cast<std::uint32_t>(copy.anchor.x()));
    mix(std::bit_cast<std::uint32_t>(copy.anchor.y()));
    mix(copy.via_count);
  }
  for (const Point& p : plan.via) {
    mix(std::bit_cast<std::uint32_t>(p.x()));
    mix(std::bit_cast<std::uint32_t>(p.y()));
  }
  mix(static_cast<std::uint32_t>(plan.metrics.err));
  return hash;
}

// Walks a transition from `from` through `via` to `to`: every segment clear of the vase, its
// length added to `path`, `from` left at `to`.
void walk_transition(Point& from, std::span<const Point> via, const Point& to, double& path) {
  for (std::size_t v = 0; v <= via.size(); ++v) {
    const Point next = v < via.size() ? via[v] : to;
    CHECK(wiper::test::Geometry::segment_clearance(
              std::span<const Point>(g_vase), static_cast<double>(from.x()),
              static_cast<double>(from.y()), static_cast<double>(next.x()),
              static_cast<double>(next.y()), 0.001) > 0.0);
    path += static_cast<double>((next - from).norm());
    from = next;
  }
}

// digest() and every copy's entry and the end's waypoints.
std::uint32_t entries_digest(const Planner::Plan& plan) {
  std::uint32_t hash = digest(plan);
  auto mix = [&hash](std::uint32_t word) {
    for (int byte = 0; byte < 4; ++byte) {
      hash = (hash ^ ((word >> (8 * byte)) & 0xFFu)) * 16777619u;
    }
  };
  for (const auto& copy : plan.copies) {
    mix(std::bit_cast<std::uint32_t>(copy.entry_phase));
    mix(copy.reversed ? 1u : 0u);
  }
  mix(static_cast<std::uint32_t>(plan.end_first_via) << 16 | plan.end_via_count);
  return hash;
}

}  // namespace

TEST_GROUP(WipingPlanner){};

TEST(WipingPlanner, APlanCoversTheTableAndNeitherCopiesNorTransitionsTouchTheVase) {
  make_table();
  const wiper::PlannerOptions<float> options = options_with_seed(3);
  CHECK_EQUAL(wiper::Status::ok,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options, g_plan));
  const wiper::PlanMetrics& m = g_plan.metrics;
  CHECK(m.reached_target);
  CHECK(m.required_coverage >= m.raster_target);
  CHECK(m.raster_target >= 0.995);
  CHECK(g_plan.copies.size() >= 8);
  // The order visits every copy once.
  std::array<bool, 48> seen{};
  for (const auto& copy : g_plan.copies) {
    bool found = false;
    for (std::size_t i = 0; i < g_planner.layout().size(); ++i) {
      if (g_planner.layout().copies()[i] == copy.cell) {
        CHECK(!seen[i]);
        seen[i] = true;
        found = true;
      }
    }
    CHECK(found);
  }
  // No copy touches the vase; no transition (start → first included) comes near it; the
  // path length is the sum of the transitions' segments.
  double path = 0.0;
  Point from = options.start;
  for (const auto& copy : g_plan.copies) {
    wiper::StaticVector<Point, 32> hull;
    CHECK_EQUAL(wiper::Status::ok,
                g_planner.sprites().placed_hull(copy.cell.sprite, copy.anchor, hull));
    CHECK(!wiper::test::Geometry::touch(std::span<const Point>(hull.span()),
                                        std::span<const Point>(g_vase), 0.002));
    walk_transition(from, std::span(g_plan.via.data() + copy.first_via, copy.via_count),
                    copy.anchor, path);
  }
  DOUBLES_EQUAL(path, m.path_length_m, 1e-4);
}

TEST(WipingPlanner, TheSameSeedGivesTheSamePlanBitForBitOnHostAndTarget) {
  make_table();
  CHECK_EQUAL(wiper::Status::ok,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options_with_seed(11), g_plan));
  const std::uint32_t first = digest(g_plan);
  CHECK_EQUAL(wiper::Status::ok,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options_with_seed(11), g_plan));
  UNSIGNED_LONGS_EQUAL(first, digest(g_plan));
  // The value the host computed: the board must compute the same plan.
  UNSIGNED_LONGS_EQUAL(0xf9277803u, first);
  // With entries and an end point: the same again (the entries' search on both).
  CHECK_EQUAL(wiper::Status::ok, g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f),
                                                entering(11, Point(0.75f, 0.55f)), g_plan));
  UNSIGNED_LONGS_EQUAL(0x48097bdau, entries_digest(g_plan));
}

TEST(WipingPlanner, BadInputIsRefused) {
  make_table();
  wiper::PlannerOptions<float> options = options_with_seed(1);
  options.gamma_m = -1.0f;
  CHECK_EQUAL(wiper::Status::out_of_range,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options, g_plan));
  options = options_with_seed(1);
  CHECK_EQUAL(wiper::Status::non_finite_input,
              g_planner.plan(g_region, g_stroke, Point(NAN, 0.0f), options, g_plan));
  options.search.coverage_target = 2.0;
  CHECK_EQUAL(wiper::Status::out_of_range,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options, g_plan));
  // A start inside the vase cannot be left without crossing it.
  options = options_with_seed(1);
  options.start = Point(0.42f, 0.3f);
  CHECK_EQUAL(wiper::Status::unreachable,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options, g_plan));
  // A swept footprint needs rows of several spans: this planner holds one a row.
  CHECK(!Planner::kSwept);
  options = options_with_seed(1);
  options.footprint = wiper::FootprintModel::swept;
  options.swept_path = g_stroke;
  options.tool_radius_m = 0.02f;
  CHECK_EQUAL(wiper::Status::over_capacity,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options, g_plan));
}

TEST(WipingPlanner, ATableTooLargeForTheFootprintIsRefusedWithTheCopiesItNeeds) {
  // A plan that reached its target has at least the bound's copies.
  make_table();
  CHECK_EQUAL(wiper::Status::ok,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options_with_seed(3), g_plan));
  CHECK(g_planner.copies_needed() > 0);
  CHECK(g_plan.copies.size() >= g_planner.copies_needed());
  const std::uint32_t before = digest(g_plan);
  // 2.0 m × 1.5 m: no copy wipes more than the largest ellipse, π·0.13·0.078 m² at scale 1.3,
  // so about 3 m² × 0.995 / that ≈ 94 copies are needed, more than the 48 this planner holds.
  // By centre a copy counts the cells whose centre it holds, which lie within the ellipse grown
  // by half a cell's diagonal h: the bound is at least 3 m² × 0.995 / π(0.13 + h)(0.078 + h).
  const auto large = wiper::test::rectangle<float>(0.0, 0.0, 2.0, 1.5);
  wiper::RegionOptions<float> region_options;
  region_options.cells_along_longer_side = 40;
  CHECK_EQUAL(wiper::Status::ok,
              Planner::RegionType::from_polygons(large, {}, region_options, g_region));
  CHECK_EQUAL(wiper::Status::over_capacity,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options_with_seed(3), g_plan));
  const double by_area = 3.0 * 0.995 / (3.14159265 * 0.13 * 0.078);
  const double h = static_cast<double>(g_region.grid().cell_m) / std::sqrt(2.0);
  const double by_grown_area = 3.0 * 0.995 / (3.14159265 * (0.13 + h) * (0.078 + h));
  CHECK(by_grown_area > 48.0);
  CHECK(static_cast<double>(g_planner.copies_needed()) >= by_grown_area);
  CHECK(static_cast<double>(g_planner.copies_needed()) <= 3.0 * by_area);
  UNSIGNED_LONGS_EQUAL(before, digest(g_plan));  // the refused plan left the last one as it was
}

// The tray of issue 17: 0.42 m × 0.26 m, a mug of 8 cm 7 cm from its edge, a 2 cm tool, and
// a stroke whose phase-0 point lies on the edge of its (grown) footprint, just outside the
// inscribed polygon a learnt hull is simplified to. A copy clear of the mug could still have
// its anchor within the tool's radius of it, where no route starts; such a copy is never laid
// out, so every seed plans, and every anchor keeps the route's clearance (the distance is
// checked here on the polygon, independently).
TEST(WipingPlanner, EveryAnchorIsClearOfTheKeepOutsSoEverySeedPlansTheTray) {
  const auto tray = wiper::test::rectangle<float>(0.0, 0.0, 0.42, 0.26);
  const auto mug = wiper::test::ellipse<float, 16>(0.11, 0.13, 0.04, 0.04);
  const std::array<std::span<const Point>, 1> keep_outs{mug};
  wiper::RegionOptions<float> region_options;
  region_options.cells_along_longer_side = 40;
  WIPER_ASSERT(Planner::RegionType::from_polygons(tray, keep_outs, region_options, g_region) ==
               wiper::Status::ok);
  // A 0.08 m disc grown by the tool (0.1 m), the anchor 1.5 mm outside its edge.
  const auto footprint = wiper::test::ellipse<float, 24>(0.0, 0.0, 0.05, 0.05);
  const Point anchor(0.0515f, 0.0f);
  const float route_clearance = 0.02f + g_region.keep_out_clearance() / 2.0f;
  for (std::uint32_t seed = 1; seed <= 6; ++seed) {
    wiper::PlannerOptions<float> options = options_with_seed(seed);
    options.tool_radius_m = 0.02f;
    options.search.iterations = 40000;
    CHECK_EQUAL(wiper::Status::ok, g_planner.plan(g_region, footprint, anchor, options, g_plan));
    for (const auto& copy : g_plan.copies) {
      double nearest = 1e9;
      for (std::size_t i = 0; i < mug.size(); ++i) {
        const Eigen::Vector2d a = mug[i].cast<double>();
        const Eigen::Vector2d b = mug[(i + 1) % mug.size()].cast<double>();
        const Eigen::Vector2d p = copy.anchor.cast<double>();
        const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
        nearest = std::min(nearest, (a + t * (b - a) - p).norm());
      }
      CHECK(nearest >= static_cast<double>(route_clearance));
    }
  }
}

TEST(WipingPlanner, CopiesAreEnteredWhereTheirStrokesPassAndTheEntriesShortenThePathToTheEnd) {
  make_table();
  const wiper::PlannerOptions<float> options = entering(5, Point(0.75f, 0.05f));
  CHECK_EQUAL(wiper::Status::ok,
              g_planner.plan(g_region, g_stroke, Point(0.1f, 0.0f), options, g_plan));
  const wiper::PlanMetrics& m = g_plan.metrics;
  CHECK(m.reached_target);
  std::size_t off_anchor = 0;
  std::size_t reversed = 0;
  double path = 0.0;
  Point from = options.start;
  for (const auto& copy : g_plan.copies) {
    // The entry is the stroke's point at the entry phase under the copy's H (Eq. (7)): the
    // anchor plus the sample's offset from the stroke's anchor, rotated and scaled.
    const double k = static_cast<double>(copy.entry_phase) * 12.0;
    const auto sample = static_cast<std::size_t>(std::lround(k));
    DOUBLES_EQUAL(static_cast<double>(sample), k, 1e-4);
    const Eigen::Vector2d offset = (g_stroke_path[sample % 12] - Point(0.1f, 0.0f)).cast<double>();
    double sine = 0.0;
    double cosine = 0.0;
    wiper::sin_cos(static_cast<double>(copy.rotation_rad), sine, cosine);
    const double s = static_cast<double>(copy.scale);
    const double ex =
        static_cast<double>(copy.anchor.x()) + s * (cosine * offset.x() - sine * offset.y());
    const double ey =
        static_cast<double>(copy.anchor.y()) + s * (sine * offset.x() + cosine * offset.y());
    DOUBLES_EQUAL(ex, static_cast<double>(copy.entry.x()), 1e-5);
    DOUBLES_EQUAL(ey, static_cast<double>(copy.entry.y()), 1e-5);
    off_anchor += sample != 0 ? 1 : 0;
    reversed += copy.reversed ? 1 : 0;
    // Transitions run from the last entry (where the last stroke ended) to this one.
    walk_transition(from, std::span(g_plan.via.data() + copy.first_via, copy.via_count), copy.entry,
                    path);
  }
  walk_transition(from, std::span(g_plan.via.data() + g_plan.end_first_via, g_plan.end_via_count),
                  options.end, path);
  DOUBLES_EQUAL(path, m.path_length_m, 1e-4);
  CHECK(off_anchor > g_plan.copies.size() / 2);  // most copies are entered elsewhere
  CHECK(reversed > 0);
  // Shorter than every copy from its anchor (the same layout and end): by a tenth at least.
  CHECK(m.path_length_m < 0.9 * m.anchor_path_length_m);
}
