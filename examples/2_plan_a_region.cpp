// Tutorial 2: plan a region (the paper's §III-A/B). A table with a cup on it is rastered, the
// stroke's footprint is laid out in rotated and scaled copies by simulated annealing until the
// coverage target holds (the error ERR of Eq. (11)), the transitions are routed around the cup
// and the copies are ordered into a short path (Eq. (12)).
//
//   2_plan_a_region [SEED]
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <span>

#include "algo/planner/wiping_planner.hpp"

namespace {

using Point = wiper::Point2<float>;
// Cells, copies, outline vertices, keep-outs, footprint vertices, sprite rows, sprites,
// waypoints, the ordering's open set: every array of the planner is sized from these.
using Capacity = wiper::PlannerCapacity<4096, 64, 16, 2, 32, 24, 180, 512, 4096>;
using Planner = wiper::WipingPlanner<float, Capacity>;

// A convex polygon of n vertices on an ellipse, counter-clockwise.
template <std::size_t N>
std::array<Point, N> ellipse(float cx, float cy, float rx, float ry) {
  std::array<Point, N> points;
  for (std::size_t i = 0; i < N; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / N;
    points[i] = Point(cx + rx * std::cos(a), cy + ry * std::sin(a));
  }
  return points;
}

}  // namespace

int main(int argc, char** argv) {
  // An 0.8 m × 0.5 m table with a cup 8 cm across, and the stroke's footprint: 20 × 12 cm.
  const std::array<Point, 4> table{Point(0, 0), Point(0.8f, 0), Point(0.8f, 0.5f), Point(0, 0.5f)};
  const auto cup = ellipse<12>(0.55f, 0.3f, 0.04f, 0.04f);
  const auto stroke = ellipse<24>(0.0f, 0.0f, 0.1f, 0.06f);
  const Point anchor(0.1f, 0.0f);  // where the stroke's phase 0 is: copies are placed by it

  const auto region = std::make_unique<Planner::RegionType>();
  const std::array<std::span<const Point>, 1> keep_outs{cup};
  wiper::RegionOptions<float> raster;
  raster.cells_along_longer_side = 50;
  if (const wiper::Status s = Planner::RegionType::from_polygons(table, keep_outs, raster, *region);
      s != wiper::Status::ok) {
    std::fprintf(stderr, "region: %s\n", wiper::to_string(s));
    return 1;
  }

  wiper::PlannerOptions<float> options;
  options.search.seed = argc > 1 ? static_cast<std::uint32_t>(std::atoi(argv[1])) : 1;
  options.has_start = true;
  options.start = Point(0.05f, 0.05f);  // where the tool is: the path starts there
  const auto planner = std::make_unique<Planner>();
  const auto plan = std::make_unique<Planner::Plan>();
  if (const wiper::Status s = planner->plan(*region, stroke, anchor, options, *plan);
      s != wiper::Status::ok) {
    std::fprintf(stderr, "plan: %s\n", wiper::to_string(s));
    return 1;
  }
  const wiper::PlanMetrics& m = plan->metrics;
  std::printf("%zu copies, coverage %.4f (target %.4f), overlap %.3f, spill %.3f, path %.2f m\n",
              plan->copies.size(), m.required_coverage, m.raster_target, m.overlap, m.spill,
              m.path_length_m);
  for (const wiper::PlannedCopy<float>& copy : plan->copies) {
    std::printf("  at (%.3f, %.3f) turned %5.1f deg, scaled %.2f, %u waypoints to it\n",
                static_cast<double>(copy.anchor.x()), static_cast<double>(copy.anchor.y()),
                static_cast<double>(copy.rotation_rad) * 57.29578, static_cast<double>(copy.scale),
                static_cast<unsigned>(copy.via_count));
  }
  return m.reached_target ? 0 : 1;
}
