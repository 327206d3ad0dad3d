#include "table_planner.hpp"

#include <array>
#include <cmath>

#include "algo/control/execution_plan.hpp"

namespace wiper::firmware {

int TablePlanner::cells_along_longer_side(float width_m, float height_m, float stroke_m) {
  const float longer = std::fmax(width_m, height_m);
  const float shorter = std::fmin(width_m, height_m);
  if (!(shorter > 0.0f)) {
    return 1;
  }
  // A copy, at any rotation and the largest scale, must span at most sprite_rows − 2 rows.
  const float smallest_cell = stroke_m * kMaxScale / static_cast<float>(Capacity::sprite_rows - 2);
  // n along the longer side gives about n · (n · shorter / longer + 1) cells.
  auto fits = [&](int n) {
    const auto cells = static_cast<float>(n);
    return longer / cells >= smallest_cell &&
           cells * (std::ceil(cells * shorter / longer) + 1.0f) <= static_cast<float>(kMaxCells);
  };
  int n = static_cast<int>(kMaxGridColumns);
  while (n > 4 && !fits(n)) {
    --n;
  }
  return n;
}

Status TablePlanner::block_cells_beyond_reach(const Reach& reach) {
  if (region_.grid().columns > static_cast<int>(kMaxGridColumns)) {
    return Status::over_capacity;
  }
  Reach::Reach found;
  ReachMaskReport<float> report;
  WIPER_TRY(block_unreachable_cells<kMaxGridColumns + 1>(
      region_, [&](const Point2<float>& p) { return reach.at(p, found); }, 1, report));
  if (report.any_unreachable) {
    unreachable_at_ = report.unreachable_at;
  }
  return Status::ok;
}

Result<TablePlanReport> TablePlanner::plan(const TableRequest& table, const Primitive& primitive,
                                           const Point2<float>& start, const Reach& reach,
                                           Plan& out) {
  if (primitive.hull.size() < 3) {
    return Status::empty_input;
  }
  Point2<float> low = table.outline.empty() ? Point2<float>::Zero() : table.outline[0];
  Point2<float> high = low;
  for (const Point2<float>& p : table.outline) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  for (const auto& keep_out : table.keep_outs) {
    for (const Point2<float>& p : keep_out) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
  }
  // The stroke's diameter: the longest distance between two footprint vertices.
  float stroke_m = 0.0f;
  for (const Point2<float>& a : primitive.hull) {
    for (const Point2<float>& b : primitive.hull) {
      stroke_m = std::fmax(stroke_m, (a - b).norm());
    }
  }
  // The raster reaches past the outline by the largest copy's radius, so what spills over the
  // edge is on it, and cells the arm cannot reach there are forbidden like a keep-out.
  RegionOptions<float> region_options;
  region_options.margin_m = 0.5f * stroke_m * kMaxScale;
  region_options.cells_along_longer_side =
      cells_along_longer_side(high.x() - low.x() + 2.0f * region_options.margin_m,
                              high.y() - low.y() + 2.0f * region_options.margin_m, stroke_m);
  std::array<std::span<const Point2<float>>, kMaxKeepOuts> keep_outs{};
  for (std::size_t i = 0; i < table.keep_outs.size(); ++i) {
    keep_outs[i] = table.keep_outs[i].span();
  }
  WIPER_TRY(Planner::RegionType::from_polygons(
      table.outline.span(),
      std::span<const std::span<const Point2<float>>>(keep_outs.data(), table.keep_outs.size()),
      region_options, region_));
  const std::size_t inside_cells = region_.inside_cells();
  WIPER_TRY(block_cells_beyond_reach(reach));
  if (region_.inside_cells() == 0) {
    return Status::unreachable;  // unreachable_at_: a corner of the region's cells
  }

  PlannerOptions<float> options;
  options.sprites.rotations = 12;  // 12 × 3 sprites: the board's sprite capacity
  options.sprites.scales = 3;
  options.sprites.max_scale = kMaxScale;
  options.sprites.max_scale = kMaxScale;
  options.search.seed = table.seed;
  options.search.iterations = table.iterations;
  if (table.clock_ns != nullptr) {  // the time budget, on the board's clock
    deadline_ = {table.clock_ns,
                 table.clock_ns() + static_cast<std::uint64_t>(table.budget_ms) * 1000000u};
    options.search.progress = [](void* context, const SearchProgress& /*progress*/) {
      const auto* deadline = static_cast<const PlanDeadline*>(context);
      return deadline->clock_ns() < deadline->deadline_ns;
    };
    options.search.progress_context = &deadline_;
  }
  options.search.coverage_target = static_cast<double>(table.coverage);
  options.has_start = true;
  options.start = start;
  WIPER_TRY(planner_.plan(region_, primitive.hull.span(), primitive.anchor(), options, result_));

  // The path the arm will follow, point by point (the hull vertices are the stroke's extremes;
  // between them the reach changes by millimetres).
  Reach::Reach found;
  auto reachable = [&](const Point2<float>& p) {
    if (reach.at(p, found) != Status::ok) {
      unreachable_at_ = p;
      return false;
    }
    return true;
  };
  for (const PlannedCopy<float>& copy : result_.copies) {
    for (std::size_t i = copy.first_via; i < copy.first_via + copy.via_count; ++i) {
      if (!reachable(result_.via[i])) {
        return Status::unreachable;
      }
    }
    ExecutionCopy<float> execution;
    execution.anchor = copy.anchor;
    execution.rotation_rad = copy.rotation_rad;
    execution.scale = copy.scale;
    const Result<PlanarTransform<float>> h =
        ExecutionPlan<float, kMaxKernels, kMaxCopies, kMaxVia>::transform_of(execution,
                                                                             primitive.anchor());
    WIPER_TRY(h.status());
    for (const Point2<float>& vertex : primitive.hull) {
      if (!reachable(h->apply(vertex))) {
        return Status::unreachable;
      }
    }
  }

  // Nothing below can fail (the capacities are the plan's): `out` is written only now.
  static_assert(Capacity::copies == kMaxCopies && Capacity::via == kMaxVia);
  out.copies.clear();
  for (const PlannedCopy<float>& copy : result_.copies) {
    ExecutionCopy<float> execution;
    execution.anchor = copy.anchor;
    execution.rotation_rad = copy.rotation_rad;
    execution.scale = copy.scale;
    execution.first_via = copy.first_via;
    execution.via_count = copy.via_count;
    (void)out.copies.push_back(execution);
  }
  (void)out.via.assign(result_.via.span());
  const GridGeometry<float>& grid = region_.grid();
  const float unreachable =
      static_cast<float>(inside_cells - region_.inside_cells()) / static_cast<float>(inside_cells);
  return TablePlanReport{result_.metrics, grid.columns, grid.rows, grid.cell_m, unreachable};
}

}  // namespace wiper::firmware
