#include "table_planner.hpp"

#include <array>
#include <cmath>

#include "algo/control/execution_plan.hpp"

namespace wiper::firmware {
namespace {

// The arm's tracking error a swept footprint allows for (as `wipe plan`'s: 5 mm, the 95th
// percentile off the planned path measured on the shipped tables), at most half the radius.
constexpr float kTrackingMarginM = 0.005f;
// A re-wipe's smallest copies (as `wipe plan --wiped`'s).
constexpr float kRewipeMinScale = 0.3f;
constexpr float kHuge = 1e30f;

}  // namespace

int TablePlanner::cells_along_longer_side(float width_m, float height_m, float stroke_m,
                                          std::size_t sprite_rows) {
  const float longer = std::fmax(width_m, height_m);
  const float shorter = std::fmin(width_m, height_m);
  if (!(shorter > 0.0f)) {
    return 1;
  }
  // A copy, at any rotation and the largest scale, must span at most sprite_rows − 2 rows.
  const float smallest_cell = stroke_m * kMaxScale / static_cast<float>(sprite_rows - 2);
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

float TablePlanner::tracking_margin_m(float tool_radius_m) {
  return std::fmin(kTrackingMarginM, 0.5f * tool_radius_m);
}

float TablePlanner::keep_out_band_m(float tool_radius_m) {
  return 2.0f * tracking_margin_m(tool_radius_m);
}

Status TablePlanner::keep_missed_cells(const WipedRecord& record) {
  if (!record.valid() || !record.of(region_.grid())) {
    return Status::invalid_state;  // not a record of this table's raster
  }
  const GridGeometry<float>& grid = region_.grid();
  for (int row = 0; row < grid.rows; ++row) {
    for (int column = 0; column < grid.columns; ++column) {
      if (region_.cell(column, row) == CellClass::inside && !record.missed_near_cell(column, row)) {
        WIPER_TRY(region_.mark_wiped(column, row));
      }
    }
  }
  rewipe_cells_ = region_.inside_cells();
  return rewipe_cells_ == 0 ? Status::empty_input : Status::ok;
}

Status TablePlanner::block_cells_beyond_reach(const Reach& reach, const Box<float>& path_box) {
  if (region_.grid().columns > static_cast<int>(kMaxGridColumns)) {
    return Status::over_capacity;
  }
  Reach::Reach found;
  ReachMaskReport<float> report;
  // Beyond `path_box` the tool point never goes (a swept footprint's path stays on the table):
  // the arm need not reach there.
  auto reachable = [&](const Point2<float>& p) {
    if (p.x() < path_box.min_x || p.x() > path_box.max_x || p.y() < path_box.min_y ||
        p.y() > path_box.max_y) {
      return Status::ok;
    }
    return reach.at(p, found);
  };
  WIPER_TRY(block_unreachable_cells<kMaxGridColumns + 1>(region_, reachable, 1, report));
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
  const float tool_radius = table.tool_radius_m;
  if (!is_finite(tool_radius)) {
    return Status::non_finite_input;
  }
  if (!(tool_radius >= 0.0f && tool_radius <= kMaxToolRadiusM)) {
    return Status::out_of_range;
  }
  const bool swept = tool_radius > 0.0f;
  // A swept footprint reaches the tool's radius beyond the path, on every side.
  const float footprint_m = stroke_m + 2.0f * tool_radius;
  // A hull's raster reaches past the outline by the largest copy's radius, so what spills over
  // the edge is on it, and cells the arm cannot reach there are forbidden like a keep-out. A
  // swept footprint's path stays on the table: its copies reach the tool's radius past the edge
  // (spill off the raster counts as spill on it), and its raster is finer for it.
  const Sprites& sprites = swept ? kSweptSprites : kHullSprites;
  RegionOptions<float> region_options;
  region_options.margin_m = swept ? tool_radius : 0.5f * footprint_m * kMaxScale;
  region_options.cells_along_longer_side = cells_along_longer_side(
      high.x() - low.x() + 2.0f * region_options.margin_m,
      high.y() - low.y() + 2.0f * region_options.margin_m, footprint_m, sprites.rows);
  // The swept footprint is what the tool wipes while it runs up to the tracking margin off its
  // path; it keeps a band of two margins round each keep-out clear, not required (as `wipe plan
  // --footprint swept` at its defaults), and wipes cells by their centre.
  if (swept) {
    region_options.best_effort_band_m = keep_out_band_m(tool_radius);
    region_options.cover_with_keep_outs = CellCover::centre;
  }
  std::array<std::span<const Point2<float>>, kMaxKeepOuts> keep_outs{};
  for (std::size_t i = 0; i < table.keep_outs.size(); ++i) {
    keep_outs[i] = table.keep_outs[i].span();
  }
  WIPER_TRY(Planner::RegionType::from_polygons(
      table.outline.span(),
      std::span<const std::span<const Point2<float>>>(keep_outs.data(), table.keep_outs.size()),
      region_options, region_));
  const std::size_t inside_cells = region_.inside_cells();
  // Where the tool point may go: a hull's copies anywhere on the raster (their spill over the
  // edge is on it), a swept footprint's path on the table and its overhang, a cell beyond.
  Box<float> path_box{-kHuge, -kHuge, kHuge, kHuge};
  if (swept) {
    const float beyond = 0.5f * tool_radius + 2.0f * region_.grid().cell_m;
    path_box = {low.x() - beyond, low.y() - beyond, high.x() + beyond, high.y() + beyond};
  }
  WIPER_TRY(block_cells_beyond_reach(reach, path_box));
  const std::size_t reachable_cells = region_.inside_cells();
  if (reachable_cells == 0) {
    return Status::unreachable;  // unreachable_at_: a corner of the region's cells
  }
  rewipe_cells_ = 0;
  if (table.rewipe != nullptr) {
    WIPER_TRY(keep_missed_cells(*table.rewipe));
  }

  PlannerOptions<float> options;
  options.sprites.rotations = sprites.rotations;
  options.sprites.scales = sprites.scales;
  options.sprites.max_scale = kMaxScale;
  if (swept) {  // the tool's path over one period, as the executor runs it (the kernel models)
    swept_path_.clear();
    for (std::size_t k = 0; k < swept_path_.capacity(); ++k) {
      const float phase = static_cast<float>(k) / static_cast<float>(swept_path_.capacity());
      (void)swept_path_.push_back(
          {primitive.models[0].evaluate(phase), primitive.models[1].evaluate(phase)});
    }
    options.footprint = FootprintModel::swept;
    options.swept_path = swept_path_.span();
    options.tool_radius_m = tool_radius;
    options.tracking_margin_m = tracking_margin_m(tool_radius);
  }
  if (table.rewipe != nullptr) {  // spots of a few cells; spill costs as a missed cell does
    options.sprites.min_scale = kRewipeMinScale;
    options.weights.outside = 1;
  }
  options.search.seed = table.seed;
  options.search.iterations = table.iterations;
  // The time budget, on the board's clock (set per range), and the main loop's sign of life.
  if (table.clock_ns != nullptr || table.alive != nullptr) {
    deadline_.clock_ns = table.clock_ns;
    deadline_.alive = table.alive;
    options.search.progress = [](void* context, const SearchProgress& /*progress*/) {
      const auto* deadline = static_cast<const PlanDeadline*>(context);
      if (deadline->alive != nullptr) {
        deadline->alive();
      }
      return deadline->clock_ns == nullptr || deadline->clock_ns() < deadline->deadline_ns;
    };
    options.search.progress_context = &deadline_;
  }
  options.search.coverage_target = static_cast<double>(table.coverage);
  options.has_start = true;
  options.start = start;
  // A swept footprint stays on the table, so a table narrower than the stroke has no room for
  // a copy at the paper's scales: while the search, run to its end, places none or misses the
  // target, smaller copies are allowed too (the low end 0.6, then 0.3; as `wipe plan` does).
  // Each range's search has the whole time budget. A hull's copies may spill: its scales stay.
  const std::array<float, 3> low_scales{options.sprites.min_scale, 0.6f, kRewipeMinScale};
  const std::size_t ranges = swept && table.rewipe == nullptr ? low_scales.size() : 1;
  for (std::size_t attempt = 0; attempt < ranges; ++attempt) {
    options.sprites.min_scale = low_scales[attempt];
    if (table.clock_ns != nullptr) {
      deadline_.deadline_ns =
          table.clock_ns() + static_cast<std::uint64_t>(table.budget_ms) * 1000000u;
    }
    const Status planned =
        planner_.plan(region_, primitive.hull.span(), primitive.anchor(), options, result_);
    const bool searched_out =
        !result_.metrics.search_stopped && table.iterations == kUnboundedIterations;
    const bool narrower =
        planned == Status::keep_out_contact ||
        (planned == Status::ok && !result_.metrics.reached_target && searched_out);
    if (attempt + 1 < ranges && narrower) {
      continue;
    }
    WIPER_TRY(planned);
    break;
  }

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
      static_cast<float>(inside_cells - reachable_cells) / static_cast<float>(inside_cells);
  return TablePlanReport{result_.metrics, grid.columns, grid.rows, grid.cell_m, unreachable};
}

}  // namespace wiper::firmware
