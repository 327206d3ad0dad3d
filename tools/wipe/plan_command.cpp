#include "plan_command.hpp"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "algo/control/plan_duration.hpp"
#include "algo/control/plan_executor.hpp"
#include "algo/geometry/footprint.hpp"
#include "algo/geometry/hull_simplification.hpp"
#include "algo/planner/raster_resolution.hpp"
#include "algo/planner/reach_mask.hpp"
#include "algo/planner/wiping_planner.hpp"
#include "arm_reach.hpp"
#include "command_line.hpp"
#include "host_capacities.hpp"
#include "json_input.hpp"
#include "output_file.hpp"
#include "quote_input.hpp"
#include "stroke_models.hpp"
#include "swept_coverage.hpp"

namespace wiper::tools {
namespace {

// Where a copy may be entered: 16 phases of its period (a 0.2 m circle's entries 4 cm apart).
constexpr std::size_t kEntryPhases = 16;
// The swept footprint's path: 128 phases of a period (a 0.2 m circle's chords 5 mm long, 0.03 mm
// inside it).
constexpr std::size_t kSweptPathPoints = 128;
// The arm's tracking error the swept footprint allows for (measured: 6 mm at the 95th
// percentile off the planned path on the shipped tables).
constexpr double kTrackingMarginM = 0.005;
// A swept footprint's rows: a ring's two spans, a zigzag's legs.
constexpr std::size_t kSpansPerRow = 4;
// The host planner: float like the board's, so a plan is the same bits on both (the board's
// plans are --entries anchor without --end: it enters every copy at its anchor).
using Capacity =
    PlannerCapacity<kMaxCells, kMaxCopies, kMaxOutlineVertices, kMaxKeepOuts, kMaxFootprintVertices,
                    kMaxSpriteRows, kMaxSprites, kMaxVia, kMaxOpenSet, kEntryPhases, kSpansPerRow>;
using Planner = WipingPlanner<float, Capacity>;
using Plan = Planner::Plan;
using RegionType = Planner::RegionType;
using Point = Point2<float>;
// The learnt hull has thousands of vertices (every sample of a smooth stroke is on it); the
// planner gets a 64-vertex inscribed polygon of it, then grown by the tool's radius.
using Simplifier = HullSimplifier<float, kMaxLearntHullVertices, kMaxPlannedHullVertices>;
using GrownFootprint = Footprint<float, Capacity::hull_vertices>;

std::string describe(Status status) {
  switch (status) {
    case Status::too_few_vertices:
      return "a polygon has fewer than 3 vertices";
    case Status::self_intersecting:
      return "a polygon crosses or touches itself";
    case Status::zero_area:
      return "a polygon (or the mask) encloses nothing";
    case Status::non_finite_input:
      return "a NaN or infinite value";
    case Status::outside_region:
      return "a keep-out lies outside the outline";
    case Status::over_capacity:
      return "too large for the planner's capacity (vertices, keep-outs, cells, footprint rows "
             "or copies; a smaller --raster may help)";
    case Status::unreachable:
      return "keep-outs cut the table apart: some copies cannot be reached";
    case Status::keep_out_contact:
      return "no copy fits on the table clear of the keep-outs (a smaller --scale-range may)";
    case Status::out_of_range:
      return "a value is out of range";
    default:
      return "cannot be planned";
  }
}

void check(Status status, const std::string& what) {
  if (status != Status::ok) {
    throw InputError(what + ": " + describe(status) + " (" + to_string(status) + ")");
  }
}

// REGION.json: {"outline": [[x, y], …], "keep_out": [[[x, y], …], …]}, or a raster mask
// {"mask": {"cell_m": s, "origin": [x, y], "rows": ["0112…", …]}} (row 0 at the origin; 0
// outside, 1 to wipe, 2 forbidden).
// How finely to raster the box of the outline and the keep-outs (the grid's: a keep-out may
// reach past the table's edge): `raster` cells along its longer side, or (0) from the footprint
// (raster_resolution.hpp). Returns the cells along the longer side used.
int raster_for(const std::vector<Point>& outline, const std::vector<std::vector<Point>>& keep_outs,
               int raster, const FootprintExtent<float>& footprint,
               const SpriteOptions<float>& scales) {
  if (raster > 0) {
    return raster;
  }
  Point low = outline.front();
  Point high = outline.front();
  for (const Point& p : outline) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  for (const std::vector<Point>& keep_out : keep_outs) {
    for (const Point& p : keep_out) {
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
    }
  }
  RasterRequest request;
  request.max_cells = Capacity::cells;
  request.max_sprite_rows = Capacity::sprite_rows;
  const Result<int> cells =
      cells_along_longer_side_for(high.x() - low.x(), high.y() - low.y(), footprint,
                                  scales.min_scale, scales.max_scale, !keep_outs.empty(), request);
  // Fails only on a degenerate or non-finite box: the paper's 100, and the region says what is
  // wrong with the outline.
  return cells.ok() ? *cells : 100;
}

// REGION.json: {"outline": [[x, y], …], "keep_out": [[[x, y], …], …]}, or a raster mask
// {"mask": {"cell_m": s, "origin": [x, y], "rows": ["0112…", …]}} (row 0 at the origin; 0
// outside, 1 to wipe, 2 forbidden). Returns the cells along the longer side (a mask's own).
int load_region(const nlohmann::json& json, const std::string& path, int raster,
                const FootprintExtent<float>& footprint, const SpriteOptions<float>& scales,
                RegionOptions<float> options, RegionType& region) {
  if (json.contains("mask")) {
    const nlohmann::json& mask = json["mask"];
    if (!mask.is_object() || !mask.contains("cell_m") || !mask["cell_m"].is_number() ||
        !mask.contains("rows") || !mask["rows"].is_array() || mask["rows"].empty()) {
      throw InputError("'" + path + "': mask needs cell_m and rows");
    }
    const auto origin =
        mask.contains("origin")
            ? points_from_json(nlohmann::json::array({mask["origin"]}), "mask origin")[0]
            : Point(0.0f, 0.0f);
    std::vector<std::uint8_t> cells;
    std::size_t columns = 0;
    for (const nlohmann::json& row : mask["rows"]) {
      if (!row.is_string() || (columns != 0 && row.get<std::string>().size() != columns)) {
        throw InputError("'" + path + "': mask rows must be strings of equal length");
      }
      const std::string text = row.get<std::string>();
      columns = text.size();
      for (const char c : text) {
        if (c < '0' || c > '2') {
          throw InputError("'" + path + "': mask cells are 0, 1 or 2, got " +
                           quote_input(std::string_view(&c, 1)));
        }
        cells.push_back(static_cast<std::uint8_t>(c - '0'));
      }
    }
    check(RegionType::from_mask(static_cast<int>(columns), static_cast<int>(mask["rows"].size()),
                                mask["cell_m"].get<float>(), origin.x(), origin.y(), cells, region),
          "'" + path + "'");
    return std::max(region.grid().columns, region.grid().rows);
  }
  if (!json.contains("outline")) {
    throw InputError("'" + path + "' has no \"outline\" (or \"mask\")");
  }
  const std::vector<Point> outline = points_from_json(json["outline"], "outline");
  std::vector<std::vector<Point>> keep_outs;
  if (json.contains("keep_out")) {
    if (!json["keep_out"].is_array()) {
      throw InputError("'" + path + "': keep_out must be a list of polygons");
    }
    for (const nlohmann::json& polygon : json["keep_out"]) {
      keep_outs.push_back(points_from_json(polygon, "keep_out"));
    }
  }
  std::vector<std::span<const Point>> spans(keep_outs.begin(), keep_outs.end());
  // (Fewer than three vertices: from_polygons says so.)
  options.cells_along_longer_side =
      outline.size() < 3 ? 100 : raster_for(outline, keep_outs, raster, footprint, scales);
  check(RegionType::from_polygons(outline, spans, options, region), "'" + path + "'");
  return options.cells_along_longer_side;
}

// Marks wiped every inside cell of `region` without a missed sample of `map` (SweptCoverage::
// map(): '2' missed, at sample centres) in it or its eight neighbours; returns the cells left to
// wipe.
std::size_t mark_wiped_cells(const nlohmann::json& map, const std::string& path,
                             RegionType& region) {
  if (!map.contains("cell_m") || !map["cell_m"].is_number() || !map.contains("origin") ||
      !map.contains("rows") || !map["rows"].is_array() || !(map["cell_m"].get<double>() > 0.0)) {
    throw InputError("'" + path + "' is not a wiped map (write it with wipe sim --out-map)");
  }
  const double step = map["cell_m"].get<double>();
  const Point origin = points_from_json(nlohmann::json::array({map["origin"]}), "origin")[0];
  const auto& grid = region.grid();
  const double cell = static_cast<double>(grid.cell_m);
  std::vector<char> missed(grid.cells(), 0);
  for (std::size_t r = 0; r < map["rows"].size(); ++r) {
    const nlohmann::json& row = map["rows"][r];
    if (!row.is_string()) {
      throw InputError("'" + path + "': rows must be strings");
    }
    const std::string text = row.get<std::string>();
    for (std::size_t c = 0; c < text.size(); ++c) {
      if (text[c] != '0' && text[c] != '1' && text[c] != '2') {
        throw InputError("'" + path + "': map cells are 0, 1 or 2");
      }
      if (text[c] != '2') {
        continue;
      }
      const double x = static_cast<double>(origin.x()) + (static_cast<double>(c) + 0.5) * step;
      const double y = static_cast<double>(origin.y()) + (static_cast<double>(r) + 0.5) * step;
      const auto column =
          static_cast<long>(std::floor((x - static_cast<double>(grid.origin_x)) / cell));
      const auto grid_row =
          static_cast<long>(std::floor((y - static_cast<double>(grid.origin_y)) / cell));
      // The cell holding the sample and its eight neighbours: a copy wipes a cell when it holds
      // its centre, so a missed sample off the centre is planned for from every side.
      for (long dr = -1; dr <= 1; ++dr) {
        for (long dc = -1; dc <= 1; ++dc) {
          const long cc = column + dc;
          const long rr = grid_row + dr;
          if (cc >= 0 && rr >= 0 && cc < grid.columns && rr < grid.rows) {
            missed[grid.index(static_cast<int>(cc), static_cast<int>(rr))] = 1;
          }
        }
      }
    }
  }
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.columns; ++c) {
      if (missed[grid.index(c, r)] == 0) {
        check(region.mark_wiped(c, r), "'" + path + "'");
      }
    }
  }
  return region.inside_cells();
}

// Two finite numbers "A,B" (`form` names them in the error).
Point parse_pair(const std::string& text, const std::string& option, const std::string& form) {
  std::istringstream in(text);
  double x = 0.0;
  double y = 0.0;
  char comma = 0;
  if (!(in >> x >> comma >> y) || comma != ',' || !in.eof() || !std::isfinite(x) ||
      !std::isfinite(y)) {
    throw UsageError("--" + option + " must be " + form + ", got '" + text + "'");
  }
  return Point(static_cast<float>(x), static_cast<float>(y));
}

Point parse_point(const std::string& text, const std::string& option) {
  return parse_pair(text, option, "X,Y in metres");
}

constexpr long kDefaultBudgetMs = 10000;

struct ProgressState {
  std::chrono::steady_clock::time_point started;
  std::chrono::steady_clock::time_point deadline;
  bool has_deadline = false;
  bool terminal = false;
};

bool report_progress(void* context, const SearchProgress& progress) {
  auto& state = *static_cast<ProgressState*>(context);
  const auto now = std::chrono::steady_clock::now();
  if (state.terminal) {
    const double by_iterations =
        static_cast<double>(progress.iteration) / static_cast<double>(progress.budget);
    const double by_time =
        state.has_deadline
            ? std::chrono::duration<double>(now - state.started).count() /
                  std::chrono::duration<double>(state.deadline - state.started).count()
            : 0.0;
    const int percent = static_cast<int>(100.0 * std::fmax(by_iterations, by_time));
    std::fprintf(stderr, "\rplan: %3d %%  %3zu copies  coverage %6.2f %%", percent, progress.copies,
                 100.0 * progress.coverage);
  }
  return !state.has_deadline || now < state.deadline;
}

nlohmann::json points_json(std::span<const Point> points) {
  nlohmann::json list = nlohmann::json::array();
  for (const Point& p : points) {
    list.push_back({p.x(), p.y()});
  }
  return list;
}

}  // namespace

int run_plan(const std::vector<std::string>& arguments) {
  const CommandLine options(
      arguments,
      {"region",      "primitive",    "raster",          "seed",     "budget-ms",
       "start",       "out",          "tool-radius",     "coverage", "iterations",
       "copies",      "optimizer",    "scale-range",     "weights",  "start-layout",
       "arm",         "table-origin", "table-normal",    "end",      "entries",
       "spill-limit", "footprint",    "tracking-margin", "wiped",    "keep-out-clearance"});
  const std::string region_path = options.required_text("region");
  const std::string primitive_path = options.required_text("primitive");
  // 0: auto, from the footprint (raster_resolution.hpp).
  int raster = 0;
  if (const auto text = options.text("raster"); text && *text != "auto") {
    raster = static_cast<int>(options.integer("raster", 0, 4, 4096));
  }
  const auto seed = static_cast<std::uint32_t>(options.integer("seed", 1, 0, 4294967295L));
  // The search ends on its target (N found and polished); the time (0: none) and the moves
  // bound it from above. Ended by time, the plan is the best so far and not reproducible.
  const long budget_ms = options.integer("budget-ms", kDefaultBudgetMs, 0, 86400000L);
  const auto iterations =
      options.text("iterations")
          ? static_cast<std::uint64_t>(options.integer("iterations", 1, 1, 100000000000L))
          : kUnboundedIterations;
  const double coverage = options.number("coverage", 0.995, 1e-6, 1.0);
  // A re-wipe (--wiped) plans a few missed cells with copies that hang over the wiped table
  // and its edges: spill there costs little (d3 = 1 unless --weights says) and is no limit.
  const bool rewipe = options.has("wiped");
  const double spill_limit = options.number("spill-limit", rewipe ? 1e6 : 0.05, 0.0, 1e6);
  // What a copy wipes: the tool's disc swept along the stroke (the default when a tool is given,
  // --tool-radius R > 0; a 2 cm tool unless it says), or the stroke's hull grown by the tool
  // (the paper's model, the default without one).
  const bool tool_given = options.number("tool-radius", 0.0, 0.0, 10.0) > 0.0;
  const std::string footprint_model =
      options.text("footprint").value_or(tool_given ? "swept" : "hull");
  if (footprint_model != "swept" && footprint_model != "hull") {
    throw UsageError("--footprint must be swept or hull, got '" + footprint_model + "'");
  }
  const double tool_radius_option = options.number(
      "tool-radius", footprint_model == "swept" ? SweptCoverage::kDefaultToolRadiusM : 0.0, 0.0,
      10.0);
  const auto tool_radius = static_cast<float>(tool_radius_option);
  if (footprint_model == "swept" && !(tool_radius > 0.0f)) {
    throw UsageError("--footprint swept needs a tool: --tool-radius R > 0");
  }
  // The swept footprint holds what the tool wipes while it runs up to this far off its path.
  const double tracking_margin_option = options.number(
      "tracking-margin", std::fmin(kTrackingMarginM, 0.5 * tool_radius_option), 0.0, 10.0);
  const auto tracking_margin = static_cast<float>(tracking_margin_option);
  if (footprint_model == "swept" && !(tracking_margin < tool_radius)) {
    throw UsageError("--tracking-margin must be below the tool's radius");
  }
  // The band round each keep-out the tool keeps clear of (swept plans): not required, not
  // judged. The path keeps the tool's radius plus the band less the margin from the keep-out, so
  // the tool's edge reaches the band while it runs the margin off its path (default: two
  // margins, the edge then a margin from the keep-out at the worst tracking the margin allows).
  const double keep_out_clearance_option = options.number(
      "keep-out-clearance", 2.0 * tracking_margin_option, tracking_margin_option, 1.0);
  if (options.has("keep-out-clearance") && footprint_model != "swept") {
    throw UsageError("--keep-out-clearance is for swept plans (--footprint swept)");
  }
  const std::string out = options.text("out").value_or("plan.json");
  const auto copies = static_cast<std::size_t>(
      options.integer("copies", 0, 0, static_cast<long>(Capacity::copies)));
  const std::string optimizer = options.text("optimizer").value_or("sa");
  if (optimizer != "sa" && optimizer != "ga") {
    throw UsageError("--optimizer must be sa or ga, got '" + optimizer + "'");
  }
  const std::string start_layout = options.text("start-layout").value_or("lattice");
  if (start_layout != "lattice" && start_layout != "gaps") {
    throw UsageError("--start-layout must be lattice or gaps, got '" + start_layout + "'");
  }
  const std::string entries = options.text("entries").value_or("any");
  if (entries != "any" && entries != "anchor") {
    throw UsageError("--entries must be any or anchor, got '" + entries + "'");
  }
  if (optimizer == "ga" && copies == 0) {
    throw UsageError("--optimizer ga needs --copies N (the genetic optimiser has no N search)");
  }

  PlannerOptions<float> planner_options;
  planner_options.search.seed = seed;
  planner_options.search.iterations = iterations;
  planner_options.search.coverage_target = coverage;
  planner_options.search.spill_limit = spill_limit;
  planner_options.tool_radius_m = tool_radius;
  planner_options.tracking_margin_m = tracking_margin;
  planner_options.keep_out_band_m = static_cast<float>(keep_out_clearance_option);
  planner_options.search.fixed_copies = copies;
  planner_options.search.start = start_layout == "gaps" ? LayoutStart::gaps : LayoutStart::lattice;
  planner_options.optimizer =
      optimizer == "ga" ? LayoutOptimizer::genetic : LayoutOptimizer::annealing;
  if (const auto start = options.text("start")) {
    planner_options.has_start = true;
    planner_options.start = parse_point(*start, "start");
  }
  if (const auto end = options.text("end")) {
    planner_options.has_end = true;
    planner_options.end = parse_point(*end, "end");
  }
  if (const auto range = options.text("scale-range")) {
    const Point low_high = parse_pair(*range, "scale-range", "LO,HI");
    if (!(low_high.x() > 0.0f) || !(low_high.x() <= low_high.y()) || !(low_high.y() <= 10.0f)) {
      throw UsageError("--scale-range must be LO,HI with 0 < LO <= HI <= 10, got '" + *range + "'");
    }
    planner_options.sprites.min_scale = low_high.x();
    planner_options.sprites.max_scale = low_high.y();
  }

  // The stroke: its hull (one period, stroke coordinates) and its phase-0 point, the anchor.
  const nlohmann::json primitive = read_json(primitive_path);
  if (!primitive.contains("hull") || !primitive.contains("model") ||
      !primitive["model"].is_array() || primitive["model"].empty() ||
      !primitive["model"][0].is_array() || primitive["model"][0].size() != 3) {
    throw InputError("'" + primitive_path +
                     "' is not a primitive (no hull or model; write it "
                     "with wipe learn)");
  }
  const std::vector<Point> stroke_hull = points_from_json(primitive["hull"], "hull");
  const Point anchor(primitive["model"][0][1].get<float>(), primitive["model"][0][2].get<float>());
  const auto simplifier = std::make_unique<Simplifier>();
  StaticVector<Point, kMaxPlannedHullVertices> simplified;
  check(simplifier->simplify(stroke_hull, simplified), "'" + primitive_path + "' hull");
  const auto grow = std::make_unique<GrownFootprint>();
  GrownFootprint::Vertices footprint;
  check(grow->compute(simplified.span(), tool_radius, footprint), "'" + primitive_path + "' hull");
  const Result<FootprintExtent<float>> extent = extent_of<float>(footprint.span());
  check(extent.status(), "'" + primitive_path + "' hull");
  // The tool's path as `wipe sim` and the board run it (the kernel models): at kSweptPathPoints
  // phases for a swept footprint, and at kEntryPhases where copies may be entered (--entries
  // any; sample 0 the anchor itself).
  auto sample_path = [&](std::size_t phases) {
    const StrokeModels models = stroke_models_from(primitive, primitive_path);
    std::vector<Point> path;
    for (std::size_t k = 0; k < phases; ++k) {
      const double phase = static_cast<double>(k) / static_cast<double>(phases);
      path.emplace_back(static_cast<float>(models[0].evaluate(phase)),
                        static_cast<float>(models[1].evaluate(phase)));
    }
    return path;
  };
  std::vector<Point> swept_path;
  if (footprint_model == "swept") {
    swept_path = sample_path(kSweptPathPoints);
    planner_options.footprint = FootprintModel::swept;
    planner_options.swept_path = swept_path;
  }
  std::vector<Point> stroke_path;
  if (entries == "any") {
    stroke_path = sample_path(kEntryPhases);
    stroke_path[0] = anchor;
    planner_options.stroke_path = stroke_path;
  }

  if (rewipe) {
    planner_options.weights.outside = 1;
  }
  if (const auto weights = options.text("weights")) {
    // Eq. (10)'s d₁, d₂, d₃: an uncovered inside cell, a cover beyond the first, a spilled one.
    std::istringstream in(*weights);
    long d1 = 0;
    long d2 = 0;
    long d3 = 0;
    char c1 = 0;
    char c2 = 0;
    if (!(in >> d1 >> c1 >> d2 >> c2 >> d3) || c1 != ',' || c2 != ',' || !in.eof() || d1 < 1 ||
        d2 < 0 || d3 < 0 || d1 > 10000 || d2 > 10000 || d3 > 10000) {
      throw UsageError(
          "--weights must be D1,D2,D3, integers with 1 <= D1 and 0 <= D2, D3 <= "
          "10000, got '" +
          *weights + "'");
    }
    planner_options.weights = {static_cast<std::int32_t>(d1), static_cast<std::int32_t>(d2),
                               static_cast<std::int32_t>(d3)};
  }
  const nlohmann::json region_json = read_json(region_path);
  // The scales a copy may take: --scale-range's; else the paper's [0.9, 1.3], and while the
  // target is not reached, smaller copies allowed too (the low end 0.6, then 0.3) for what those
  // cannot reach (a strip narrower than the stroke beside a keep-out); a re-wipe's few missed
  // cells: [0.3, 1.3] from the start.
  std::vector<float> low_scales = {planner_options.sprites.min_scale};
  if (!options.has("scale-range")) {
    low_scales = rewipe ? std::vector<float>{0.3f} : std::vector<float>{0.9f, 0.6f, 0.3f};
  }
  const int raster_option = raster;
  const auto region = std::make_unique<RegionType>();
  std::optional<std::size_t> rewipe_cells;
  std::optional<ArmReach> arm;
  ReachMaskReport<float> reach_report;
  ProgressState progress;
  progress.terminal = isatty(STDERR_FILENO) != 0;
  progress.has_deadline = budget_ms > 0;
  planner_options.search.progress = report_progress;
  planner_options.search.progress_context = &progress;
  const auto started = std::chrono::steady_clock::now();
  const auto planner = std::make_unique<Planner>();
  const auto plan = std::make_unique<Plan>();
  for (std::size_t attempt = 0; attempt < low_scales.size(); ++attempt) {
    planner_options.sprites.min_scale = low_scales[attempt];
    // A swept copy's wiped band ends at the keep-out clearance (--keep-out-clearance): within it
    // nothing is required.
    RegionOptions<float> region_options;
    if (footprint_model == "swept") {  // its cells by centre, keep-outs or not
      region_options.best_effort_band_m = static_cast<float>(keep_out_clearance_option);
      region_options.cover_with_keep_outs = CellCover::centre;
    }
    raster = load_region(region_json, region_path, raster_option, *extent, planner_options.sprites,
                         region_options, *region);
    // A re-wipe (--wiped MAP.json, `wipe sim --out-map`'s): only the cells where the map shows a
    // missed sample stay to be wiped; the rest of the table is free to cover.
    if (const auto wiped = options.text("wiped")) {
      rewipe_cells = mark_wiped_cells(read_json(*wiped), *wiped, *region);
      if (*rewipe_cells == 0) {
        throw InputError("'" + *wiped + "' shows nothing missed on '" + region_path +
                         "': there is nothing to re-wipe");
      }
    }

    // The arm's reach (--arm lwr4): cells beyond it are blocked as the board blocks them, at the
    // corners of blocks about the board's cells (a corner grid of about its 1000 cells).
    arm.reset();
    reach_report = {};
    if (const auto model = options.text("arm")) {
      if (*model != "lwr4") {
        throw UsageError("--arm must be lwr4, got '" + *model + "'");
      }
      const auto& grid = region->grid();
      const double cell = static_cast<double>(grid.cell_m);
      const Eigen::Vector2d centre(static_cast<double>(grid.origin_x) + 0.5 * cell * grid.columns,
                                   static_cast<double>(grid.origin_y) + 0.5 * cell * grid.rows);
      const Eigen::Vector3d normal =
          options.text("table-normal")
              ? ArmReach::parse_normal(*options.text("table-normal"), "table-normal")
              : Eigen::Vector3d::UnitZ();
      arm.emplace(options.text("table-origin")
                      ? ArmReach::parse_origin(*options.text("table-origin"), "table-origin")
                      : ArmReach::centring(centre, normal),
                  normal);
      const int stride = std::max(
          1, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(grid.cells()) / 1000.0))));
      check(block_unreachable_cells<kMaxCells + 2>(
                *region, [&](const Point& p) { return arm->at(p); }, stride, reach_report),
            "the arm's reach");
      if (region->inside_cells() == 0) {
        throw InputError("cannot plan '" + region_path +
                         "': the whole table is beyond the LWR4's reach (at " +
                         ArmReach::where(static_cast<double>(reach_report.unreachable_at.x()),
                                         static_cast<double>(reach_report.unreachable_at.y())) +
                         "); give --table-origin");
      }
    } else if (options.text("table-origin") || options.text("table-normal")) {
      throw UsageError(
          std::string(options.text("table-origin") ? "--table-origin" : "--table-normal") +
          " needs --arm lwr4");
    }

    // Each range's search has the whole --budget-ms.
    progress.started = std::chrono::steady_clock::now();
    progress.deadline = progress.started + std::chrono::milliseconds(budget_ms);

    const Status planned = planner->plan(*region, footprint.span(), anchor, planner_options, *plan);
    if (progress.terminal) {
      std::fprintf(stderr, "\r%60s\r", "");
    }
    if (planned == Status::over_capacity && planner->copies_needed() > Capacity::copies) {
      throw InputError("cannot plan '" + region_path + "': the table needs at least " +
                       std::to_string(planner->copies_needed()) +
                       " copies of this footprint, more than the planner holds (" +
                       std::to_string(Capacity::copies) +
                       "): teach a larger stroke, raise --scale-range or plan a smaller region");
    }
    // Not reached with the search run to its end (not cut by --budget-ms or --iterations):
    // smaller copies may reach what these could not.
    const bool last = attempt + 1 == low_scales.size();
    const bool searched_out = !plan->metrics.search_stopped && !options.has("iterations");
    if (!last && (planned == Status::keep_out_contact ||
                  (planned == Status::ok && !plan->metrics.reached_target && searched_out))) {
      continue;
    }
    check(planned, "cannot plan '" + region_path + "'");
    break;
  }
  const double time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();

  nlohmann::json placements = nlohmann::json::array();
  for (const auto& copy : plan->copies) {
    double sine = 0.0;
    double cosine = 0.0;
    sin_cos(static_cast<double>(copy.rotation_rad), sine, cosine);
    const double a = static_cast<double>(copy.scale) * cosine;
    const double b = static_cast<double>(copy.scale) * sine;
    // Eq. (7): world = s·R(θ)·(f − anchor) + anchor_world = [a −b; b a]·f + t.
    const Eigen::Vector2d to = copy.anchor.cast<double>();
    const Eigen::Vector2d from = anchor.cast<double>();
    const double tx = to.x() - (a * from.x() - b * from.y());
    const double ty = to.y() - (b * from.x() + a * from.y());
    std::vector<Point> hull;
    for (const Point& vertex : footprint) {
      const Eigen::Vector2d p = vertex.cast<double>();
      hull.emplace_back(static_cast<float>(a * p.x() - b * p.y() + tx),
                        static_cast<float>(b * p.x() + a * p.y() + ty));
    }
    placements.push_back({{"x", copy.anchor.x()},
                          {"y", copy.anchor.y()},
                          {"theta", copy.rotation_rad},
                          {"scale", copy.scale},
                          {"h", {{a, -b, tx}, {b, a, ty}}},
                          {"hull", points_json(hull)},
                          {"via", points_json(std::span<const Point>(
                                      plan->via.data() + copy.first_via, copy.via_count))},
                          {"entry_phase", copy.entry_phase},
                          {"reversed", copy.reversed},
                          {"entry", {copy.entry.x(), copy.entry.y()}}});
  }
  const nlohmann::json end_via = points_json(
      std::span<const Point>(plan->via.data() + plan->end_first_via, plan->end_via_count));
  // The path the arm will follow, point by point, as the board checks it: each transit's
  // waypoints and each copy's footprint vertices.
  if (arm) {
    auto reach = [&](const Point& p) {
      if (arm->at(p) != Status::ok) {
        throw InputError("cannot plan '" + region_path + "': the plan's path at " +
                         ArmReach::where(static_cast<double>(p.x()), static_cast<double>(p.y())) +
                         " is beyond the LWR4's reach (give --table-origin)");
      }
    };
    for (std::size_t i = 0; i < plan->copies.size(); ++i) {  // copy by copy, as the path runs
      const auto& copy = plan->copies[i];
      for (std::size_t v = copy.first_via; v < copy.first_via + copy.via_count; ++v) {
        reach(plan->via[v]);
      }
      for (const auto& vertex : placements[i]["hull"]) {
        reach(Point(vertex[0].get<float>(), vertex[1].get<float>()));
      }
    }
    for (std::size_t v = plan->end_first_via; v < plan->end_first_via + plan->end_via_count; ++v) {
      reach(plan->via[v]);
    }
    if (planner_options.has_end) {
      reach(planner_options.end);
    }
  }
  // How long the wipe will take (issue 20), as `wipe sim` and the board execute the plan: at
  // the period the speed limit allows its largest copy, from --start (without one, from the
  // first copy's start: where the tool will be is not known here).
  if (!primitive.contains("period_s") || !primitive["period_s"].is_number()) {
    throw InputError("'" + primitive_path + "' is not a primitive (no period_s)");
  }
  const double period_taught_s = primitive["period_s"].get<double>();
  const PlanDuration duration = [&] {
    const StrokeModels models = stroke_models_from(primitive, primitive_path);
    double scale_max = 0.0;
    for (const auto& copy : plan->copies) {
      scale_max = std::fmax(scale_max, static_cast<double>(copy.scale));
    }
    const TrajectoryGeneratorParameters<double> generator;
    const double period_s = PlanExecutor<double, kMaxKernels, 1, 1>::period_within_limits(
        models, period_taught_s, scale_max, generator.filter);
    Result<PlanDurationEstimator<double>> estimator =
        PlanDurationEstimator<double>::create(period_s, generator);
    check(estimator.status(), "'" + primitive_path + "' period");
    auto point = [](const Point& p) { return Point2<double>(p.cast<double>()); };
    auto via = [&](std::size_t first, std::size_t count) {
      std::vector<Point2<double>> points;
      for (std::size_t k = first; k < first + count; ++k) {
        points.push_back(point(plan->via[k]));
      }
      return points;
    };
    const Point from = planner_options.has_start ? planner_options.start
                       : plan->copies.empty()    ? Point(0.0f, 0.0f)
                                                 : plan->copies[0].entry;
    check(estimator->begin(point(from)), "the plan's duration");
    for (const auto& copy : plan->copies) {
      check(estimator->add_copy(via(copy.first_via, copy.via_count), point(copy.entry)),
            "the plan's duration");
    }
    if (planner_options.has_end) {
      check(estimator->add_end(via(plan->end_first_via, plan->end_via_count),
                               point(planner_options.end)),
            "the plan's duration");
    }
    return estimator->duration();
  }();
  const PlanMetrics& m = plan->metrics;
  const nlohmann::json metrics = {{"coverage", m.coverage},
                                  {"required_coverage", m.required_coverage},
                                  {"overlap", m.overlap},
                                  {"spill", m.spill},
                                  {"err", m.err},
                                  {"path_length_m", m.path_length_m},
                                  {"duration_s", duration.total_s()},
                                  {"duration_strokes_s", duration.strokes_s},
                                  {"duration_transits_s", duration.transits_s},
                                  {"duration_crossings_s", duration.crossings_s},
                                  {"anchor_path_length_m", m.anchor_path_length_m},
                                  {"iterations", m.iterations},
                                  {"time_ms", time_ms},
                                  {"copies", plan->copies.size()},
                                  {"coverage_target", coverage},
                                  {"raster_coverage_target", m.raster_target},
                                  {"reached_target", m.reached_target},
                                  {"spill_limit", spill_limit},
                                  {"within_spill_limit", m.within_spill_limit},
                                  {"spill_copies", m.spill_copies},
                                  {"search_stopped", m.search_stopped},
                                  {"ordering_open_set_full", m.open_set_full},
                                  {"unreachable", reach_report.unreachable()}};
  const auto& grid = region->grid();
  nlohmann::json document;
  document["format"] = "wiper.plan/1";
  document["region"] = region_json;
  document["primitive"] = primitive_path;
  document["anchor"] = {anchor.x(), anchor.y()};
  // The stroke's hull grown by the tool: the footprint (--footprint hull), else its outline.
  document["footprint"] = points_json(footprint.span());
  document["footprint_model"] = footprint_model;
  document["rewipe"] = rewipe_cells ? nlohmann::json({{"wiped_map", *options.text("wiped")},
                                                      {"cells_to_wipe", *rewipe_cells}})
                                    : nlohmann::json(nullptr);
  document["tool_radius_m"] = tool_radius_option;
  document["tool"] = {{"shape", "disc"}, {"radius_m", tool_radius_option}};
  if (footprint_model == "swept") {
    document["tracking_margin_m"] = tracking_margin_option;
  }
  // The band round each keep-out neither required nor judged (a hull plan: the region's own).
  document["keep_out_clearance_m"] = footprint_model == "swept"
                                         ? keep_out_clearance_option
                                         : static_cast<double>(region->keep_out_clearance());
  if (!swept_path.empty()) {  // stroke coordinates, as the footprint: H of each copy places it
    document["swept_path"] = points_json(swept_path);
  }
  document["scale_range"] = {planner_options.sprites.min_scale, planner_options.sprites.max_scale};
  document["raster"] = {{"cells_along_longer_side", raster},
                        {"cell_m", grid.cell_m},
                        {"columns", grid.columns},
                        {"rows", grid.rows},
                        {"origin", {grid.origin_x, grid.origin_y}}};
  document["arm"] =
      arm ? nlohmann::json(
                {{"model", "lwr4"},
                 {"table_origin", {arm->origin().x(), arm->origin().y(), arm->origin().z()}},
                 {"table_normal", {arm->normal().x(), arm->normal().y(), arm->normal().z()}}})
          : nlohmann::json(nullptr);
  document["seed"] = seed;
  document["start"] = planner_options.has_start
                          ? nlohmann::json({planner_options.start.x(), planner_options.start.y()})
                          : nlohmann::json(nullptr);
  document["end"] = planner_options.has_end
                        ? nlohmann::json({planner_options.end.x(), planner_options.end.y()})
                        : nlohmann::json(nullptr);
  document["end_via"] = end_via;
  document["entries"] = entries;
  document["placements"] = placements;
  document["metrics"] = metrics;
  write_atomically(out, document.dump(1));

  nlohmann::json summary = metrics;
  summary["out"] = out;
  summary["optimizer"] = optimizer;
  std::cout << summary.dump() << '\n';
  if (!m.reached_target) {
    std::cerr << "wipe plan: warning: coverage " << m.required_coverage << " is below the target "
              << m.raster_target
              << (m.search_stopped || m.iterations >= iterations
                      ? " (the search ran out of --budget-ms or --iterations)\n"
                      : " (the copies ran out: the capacity, or keep-outs)\n");
  }
  return 0;
}

}  // namespace wiper::tools
