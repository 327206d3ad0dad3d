#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "algo/geometry/convex_hull.hpp"
#include "algo/planner/coverage_layout.hpp"
#include "algo/planner/footprint_sprites.hpp"
#include "algo/planner/layout_annealing.hpp"
#include "algo/planner/layout_genetic.hpp"
#include "algo/planner/ordering.hpp"
#include "algo/planner/region.hpp"
#include "algo/planner/stroke_entries.hpp"
#include "algo/planner/transition_routes.hpp"

namespace wiper {

/// Static capacities of one planner instantiation (every array is sized from these).
template <std::size_t Cells, std::size_t Copies, std::size_t OutlineVertices = 64,
          std::size_t KeepOuts = 8, std::size_t HullVertices = 64, std::size_t SpriteRows = 64,
          std::size_t Sprites = 256, std::size_t Via = 512, std::size_t OpenSet = 4096,
          std::size_t EntryPhases = 1, std::size_t SpansPerRow = 1,
          std::size_t PoolRows = Sprites* SpriteRows>
struct PlannerCapacity {
  static constexpr std::size_t cells = Cells;
  static constexpr std::size_t copies = Copies;
  static constexpr std::size_t outline_vertices = OutlineVertices;
  static constexpr std::size_t keep_outs = KeepOuts;
  static constexpr std::size_t hull_vertices = HullVertices;
  static constexpr std::size_t sprite_rows = SpriteRows;  ///< rows of one placed footprint
  static constexpr std::size_t sprites = Sprites;         ///< rotations × scales
  /// Rows of all sprites together: every sprite at its most rows by default; fewer when no
  /// set of sprites planned uses them all (fewer rotations when the rows are many).
  static constexpr std::size_t pool_rows = PoolRows;
  /// Wiped spans: one per row for the stroke's hull; a swept footprint (FootprintModel::swept)
  /// needs two on a ring's rows, more for a path that crosses a row often.
  static constexpr std::size_t spans_per_row = SpansPerRow;
  static constexpr std::size_t pool_spans = pool_rows * SpansPerRow;
  static constexpr std::size_t sprite_spans = SpriteRows * SpansPerRow;
  static constexpr std::size_t via = Via;           ///< transition waypoints, all together
  static constexpr std::size_t open_set = OpenSet;  ///< the ordering A*'s open set
  /// Phases a copy may be entered at (PlannerOptions::stroke_path's samples at most; 1: every
  /// copy at phase 0, the paper's way).
  static constexpr std::size_t entry_phases = EntryPhases;
};

/// What a copy wipes: the convex hull of the stroke's path (the paper's model, grown by the
/// tool's radius by the caller), or the area the tool's contact disc sweeps along the path (not
/// convex: a looping stroke leaves its loop's middle unwiped).
enum class FootprintModel : std::uint8_t { hull, swept };

/// Which optimiser lays the copies out. Annealing is the default: on the same error and time
/// it reaches lower ERR than the genetic optimiser (docs/planner.md, "SA against GA").
enum class LayoutOptimizer : std::uint8_t { annealing, genetic };

template <typename Scalar>
struct PlannerOptions {
  LayoutOptimizer optimizer = LayoutOptimizer::annealing;  ///< genetic needs search.fixed_copies
  SpriteOptions<Scalar> sprites{};
  LayoutSearchOptions search{};  ///< coverage_target here is on the real surface, see below
  ErrorWeights weights{};
  Scalar tool_radius_m = Scalar(0);  ///< the tool's contact radius; routes keep it clear
  /// FootprintModel::hull: plan()'s `hull` is the footprint (grown by the tool's radius by the
  /// caller). swept: the disc of tool_radius_m (> 0) swept along `swept_path`, the stroke's
  /// path over one period (stroke coordinates, as the hull; at most Capacity::hull_vertices
  /// points, the last joining the first); `hull` is then not used.
  FootprintModel footprint = FootprintModel::hull;
  std::span<const Point2<Scalar>> swept_path{};
  /// The swept footprint is the disc of tool_radius_m − tracking_margin_m: what the tool wipes
  /// even when it runs that far off its path (the arm's tracking error), 0 <= margin < radius.
  Scalar tracking_margin_m = Scalar(0);
  /// The band round each keep-out the swept tool keeps clear of, beyond the region's clearance:
  /// the placed path keeps tool_radius_m + keep_out_band_m − tracking_margin_m from a keep-out,
  /// so the tool's edge reaches the band while it runs the margin off its path. At least the
  /// margin; negative: two margins.
  Scalar keep_out_band_m = Scalar(-1);
  /// How far the swept footprint's path (the tool's centre) may run off the table: half the
  /// tool's disc still on it at the default, half the radius. Negative: that default.
  Scalar path_overhang_m = Scalar(-1);
  Scalar gamma_m = Scalar(0);  ///< Eq. (12)'s γ; 0: the shortest transition (admissible)
  bool has_start = false;      ///< the tool's position, where the path begins
  Point2<Scalar> start{Scalar(0), Scalar(0)};
  bool has_end = false;  ///< where the tool goes after the last copy
  Point2<Scalar> end{Scalar(0), Scalar(0)};
  /// The stroke's path at K phases k/K (stroke coordinates, as the hull; sample 0 is the
  /// anchor). Given, each copy may be entered at any of them and run either way (order × entry
  /// × direction, stroke_entries.hpp); empty: every copy from its anchor, forward.
  std::span<const Point2<Scalar>> stroke_path{};
  Scalar turn_cost_m = EntryOptions<Scalar>{}.turn_cost_m;  ///< κ of the entries' turn cost
};

/// The plan's figures (§1 of the notes). coverage, overlap and spill are on the raster:
/// coverage = inside cells with p >= 1 / inside cells, overlap = Σ_inside max(p − 1, 0) /
/// inside cells, spill = Σ_outside p / inside cells (off-grid cells included). The coverage
/// target applies to required_coverage: inside cells beside a keep-out are best effort (a
/// convex copy may not cover such a cell whole without touching the keep-out).
struct PlanMetrics {
  double coverage = 0.0;
  double required_coverage = 0.0;  ///< without the cells beside keep-outs: the target's measure
  double overlap = 0.0;
  double spill = 0.0;
  std::int64_t err = 0;
  double path_length_m = 0.0;  ///< start and end (if given) and every transition, routes included
  /// The same for every copy entered at its anchor, forward (the paper's way; the ordering of
  /// the anchors): what the entries saved.
  double anchor_path_length_m = 0.0;
  double raster_target = 0.0;  ///< the raster coverage that guarantees the requested one
  std::uint64_t iterations = 0;
  bool reached_target = false;
  /// spill <= LayoutSearchOptions::spill_limit, and the copies added beyond N to keep it.
  bool within_spill_limit = false;
  std::uint32_t spill_copies = 0;
  bool open_set_full = false;   ///< the ordering's A* finished greedily (then polished)
  bool search_stopped = false;  ///< the progress callback ended the search (time budget)
};

/// One copy in execution order: H of Eq. (7) as anchor, rotation and scale, the waypoints of
/// the transition into it (via[first_via … first_via + via_count)), and where its stroke is
/// entered: one period from `entry_phase`, reversed or not (at `entry`, world metres).
template <typename Scalar>
struct PlannedCopy {
  CopyPlacement cell;
  Point2<Scalar> anchor;  ///< world metres: where the stroke's anchor point goes
  Scalar rotation_rad;
  Scalar scale;
  std::uint16_t first_via;
  std::uint16_t via_count;
  Scalar entry_phase;
  bool reversed;
  Point2<Scalar> entry;
};

template <typename Scalar, typename Capacity>
struct WipingPlan {
  StaticVector<PlannedCopy<Scalar>, Capacity::copies> copies;
  StaticVector<Point2<Scalar>, Capacity::via> via;
  /// The transition to the end point after the last copy (PlannerOptions::has_end).
  std::uint16_t end_first_via = 0;
  std::uint16_t end_via_count = 0;
  PlanMetrics metrics;
};

/// The planner of §III-A/B: covers the region with copies of the footprint (simulated
/// annealing, N by the coverage target), routes the transitions around keep-outs, orders the
/// copies (Eq. (12), polished) and reports the metrics. Every array is a member: make the
/// planner static (it is large), one per thread of planning.
template <typename Scalar, typename Capacity>
class WipingPlanner {
 public:
  using RegionType =
      Region<Scalar, Capacity::outline_vertices, Capacity::keep_outs, Capacity::cells>;
  using Sprites =
      FootprintSprites<Scalar, Capacity::hull_vertices, Capacity::sprites, Capacity::pool_rows,
                       Capacity::sprite_rows, Capacity::pool_spans, Capacity::sprite_spans>;
  using Layout = CoverageLayout<Sprites, RegionType, Capacity::cells, Capacity::copies,
                                Capacity::sprite_rows + 2>;
  using Plan = WipingPlan<Scalar, Capacity>;
  using Point = Point2<Scalar>;
  /// Whether the planner holds a swept footprint (FootprintModel::swept): rows of more than one
  /// span (PlannerCapacity's SpansPerRow > 1).
  static constexpr bool kSwept = Capacity::spans_per_row > 1;

  /// Plans `region` for the stroke whose one-period convex footprint is `hull` (stroke
  /// coordinates, counter-clockwise), placed by `anchor` (the stroke's point at phase 0: the
  /// tool passes it at every phase wrap, so transitions run between anchors).
  /// Errors (the plan is then untouched): those of the sprites, the search options, the
  /// ordering and the routes (unreachable: keep-outs cut the copies apart), over_capacity (also
  /// when the table needs more copies of this footprint than the capacity: copies_needed()).
  Status plan(const RegionType& region, std::span<const Point> hull, const Point& anchor,
              const PlannerOptions<Scalar>& options, Plan& out) {
    if (!is_finite(anchor.x()) || !is_finite(anchor.y()) || !is_finite(options.gamma_m) ||
        !is_finite(options.start.x()) || !is_finite(options.start.y()) ||
        !is_finite(options.end.x()) || !is_finite(options.end.y()) ||
        !is_finite(options.turn_cost_m)) {
      return Status::non_finite_input;
    }
    if (options.gamma_m < Scalar(0) || options.turn_cost_m < Scalar(0)) {
      return Status::out_of_range;
    }
    if (options.stroke_path.size() > Capacity::entry_phases) {
      return Status::over_capacity;
    }
    stroke_path_.clear();
    if constexpr (kEntries) {
      for (const Point& p : options.stroke_path) {
        WIPER_TRY(stroke_path_.push_back(p - anchor));
      }
      if (!stroke_path_.empty()) {
        WIPER_TRY(entries_.set_stroke(stroke_path_.span()));  // checks NaN and sample 0
      }
    }
    const bool swept = options.footprint == FootprintModel::swept;
    if (hull.size() > Capacity::hull_vertices ||
        options.swept_path.size() > Capacity::hull_vertices || (swept && !kSwept)) {
      return Status::over_capacity;  // (a planner of one span a row plans hulls only)
    }
    if (swept && options.swept_path.empty()) {
      return Status::empty_input;
    }
    if (!is_finite(options.tracking_margin_m) || !is_finite(options.tool_radius_m) ||
        !is_finite(options.path_overhang_m) || !is_finite(options.keep_out_band_m)) {
      return Status::non_finite_input;
    }
    const Scalar keep_out_band = options.keep_out_band_m >= Scalar(0)
                                     ? options.keep_out_band_m
                                     : Scalar(2) * options.tracking_margin_m;
    if (swept && !(options.tracking_margin_m >= Scalar(0) &&
                   options.tracking_margin_m < options.tool_radius_m &&
                   keep_out_band >= options.tracking_margin_m)) {
      return Status::out_of_range;
    }
    WIPER_TRY(validate(options.search));
    SpriteOptions<Scalar> sprite_options = options.sprites;
    sprite_options.cover = region.cover();  // a copy wipes the cells the region counts
    relative_.clear();
    if (swept) {
      WIPER_TRY(build_swept_sprites(region, anchor, options, sprite_options));
    } else {
      for (const Point& p : hull) {
        WIPER_TRY(relative_.push_back(p - anchor));
      }
      WIPER_TRY(sprites_.build(relative_.span(), region.grid().cell_m, sprite_options));
    }
    // The anchor is on the tool's path, a tool radius inside the footprint, which keeps the
    // region's clearance from keep-outs: routes keep the radius and half the clearance. A swept
    // plan's routes keep what its paths keep (the tool presses on them too).
    const Scalar route_clearance =
        swept ? options.tool_radius_m + keep_out_band - options.tracking_margin_m +
                    region.keep_out_clearance() / Scalar(2)
              : options.tool_radius_m + region.keep_out_clearance() / Scalar(2);
    WIPER_TRY(router_.build(region, route_clearance));
    WIPER_TRY(layout_.reset(region, sprites_, options.weights));
    if constexpr (kSwept) {
      if (swept) {
        const Scalar overhang = options.path_overhang_m >= Scalar(0)
                                    ? options.path_overhang_m
                                    : options.tool_radius_m / Scalar(2);
        // The tool reaches its radius from the path, its edge kept the band less the margin
        // from a keep-out.
        layout_.set_path_sprites(&path_sprites_,
                                 static_cast<int>(std::floor(overhang / region.grid().cell_m)),
                                 options.tool_radius_m + keep_out_band - options.tracking_margin_m);
      }
    }
    // Every anchor clear for the router (a copy whose anchor is not is no copy: moved, never
    // planned), a little more than it asks so the cell next to the anchor is free too.
    layout_.set_anchor_clearance(route_clearance + region.grid().cell_m * Scalar(0.75));
    LayoutSearchOptions search = options.search;
    search.coverage_target = raster_target(region, options.search.coverage_target);
    // No layout reaches the target with fewer copies than its share of the required cells over
    // the largest footprint's: more than the capacity is a plan that cannot be made here.
    copies_needed_ =
        least_copies(layout_.counts(), sprites_.largest_inner_cells(), search.coverage_target);
    if (copies_needed_ > Capacity::copies) {
      return Status::over_capacity;
    }
    LayoutSearchReport report;
    if (options.optimizer == LayoutOptimizer::genetic) {
      WIPER_TRY(genetic_.run(layout_, search, report));
    } else {
      WIPER_TRY(annealer_.run(layout_, search, report));
    }
    const std::size_t n = layout_.size();
    if (n == 0) {
      return Status::empty_input;
    }
    // Anchors in world metres, then the transition lengths (routes where a keep-out is in the
    // way; symmetric, so each pair is routed once and mirrored).
    anchors_.clear();
    for (const CopyPlacement& copy : layout_.copies()) {
      WIPER_TRY(anchors_.push_back(layout_.anchor_of(copy)));
    }
    Status routed = Status::ok;
    Scalar shortest = Scalar(0);
    WIPER_TRY(costs_.assign(
        n,
        [&](std::size_t i, std::size_t j) {
          if (j < i) {
            return costs_.distance(j, i);  // row j is already filled
          }
          Scalar length = Scalar(0);
          const Status s = router_.route(anchors_[i], anchors_[j], scratch_via_, length);
          routed = s != Status::ok ? s : routed;
          shortest = shortest == Scalar(0) || (length > Scalar(0) && length < shortest) ? length
                                                                                        : shortest;
          return s == Status::ok ? length : Scalar(0);
        },
        [&](std::size_t i) {
          if (!options.has_start) {
            return Scalar(0);
          }
          Scalar length = Scalar(0);
          const Status s = router_.route(options.start, anchors_[i], scratch_via_, length);
          routed = s != Status::ok ? s : routed;
          return s == Status::ok ? length : Scalar(0);
        },
        [&](std::size_t i) {
          if (!options.has_end) {
            return Scalar(0);
          }
          Scalar length = Scalar(0);
          const Status s = router_.route(anchors_[i], options.end, scratch_via_, length);
          routed = s != Status::ok ? s : routed;
          return s == Status::ok ? length : Scalar(0);
        }));
    WIPER_TRY(routed);
    const Scalar gamma = options.gamma_m > Scalar(0) ? options.gamma_m : shortest;
    WIPER_TRY(order_copies(costs_, gamma, astar_, ordering_));
    const double anchor_path = ordering_.length;
    WIPER_TRY(choose_entries(options));

    // The plan, in execution order, with the waypoints of each transition: first every route
    // once to count its waypoints (nothing of `out` changes on an error), then written.
    const std::size_t phases = stroke_path_.empty() ? 1 : stroke_path_.size();
    auto entry_of = [&](std::size_t i) {
      if constexpr (kEntries) {
        return stroke_path_.empty() ? anchors_[i] : entries_.point(i, choices_[i]);
      }
      return anchors_[i];
    };
    std::size_t waypoints = 0;
    for (std::size_t k = 0; k <= ordering_.order.size(); ++k) {
      const bool last = k == ordering_.order.size();
      if ((k > 0 || options.has_start) && (!last || options.has_end)) {
        const Point from = k > 0 ? entry_of(ordering_.order[k - 1]) : options.start;
        const Point to = last ? options.end : entry_of(ordering_.order[k]);
        Scalar length = Scalar(0);
        WIPER_TRY(router_.route(from, to, scratch_via_, length));
        waypoints += scratch_via_.size();
      }
    }
    if (waypoints > Capacity::via) {
      return Status::over_capacity;
    }
    out.copies.clear();
    out.via.clear();
    double path = 0.0;
    for (std::size_t k = 0; k < ordering_.order.size(); ++k) {
      const std::size_t i = ordering_.order[k];
      const CopyPlacement& copy = layout_.copies()[i];
      const auto& sprite = sprites_.sprite(copy.sprite);
      PlannedCopy<Scalar> planned{
          copy,
          anchors_[i],
          sprite.rotation_rad,
          sprite.scale,
          static_cast<std::uint16_t>(out.via.size()),
          0,
          static_cast<Scalar>(choices_[i].phase) / static_cast<Scalar>(phases),
          choices_[i].reversed,
          entry_of(i)};
      if (k > 0 || options.has_start) {
        const Point from = k > 0 ? entry_of(ordering_.order[k - 1]) : options.start;
        WIPER_TRY(append_route(from, planned.entry, out, path));
        planned.via_count = static_cast<std::uint16_t>(out.via.size() - planned.first_via);
      }
      WIPER_TRY(out.copies.push_back(planned));
    }
    out.end_first_via = static_cast<std::uint16_t>(out.via.size());
    out.end_via_count = 0;
    if (options.has_end) {
      WIPER_TRY(append_route(entry_of(ordering_.order.back()), options.end, out, path));
      out.end_via_count = static_cast<std::uint16_t>(out.via.size() - out.end_first_via);
    }
    const CoverageCounts sums = layout_.counts();
    const double inside = sums.inside > 0 ? static_cast<double>(sums.inside) : 1.0;
    out.metrics.coverage = layout_.coverage();
    out.metrics.required_coverage = layout_.required_coverage();
    out.metrics.overlap = static_cast<double>(sums.extra) / inside;
    out.metrics.spill = static_cast<double>(sums.outside_covers) / inside;
    out.metrics.err = layout_.error();
    out.metrics.path_length_m = path;
    out.metrics.anchor_path_length_m = anchor_path;
    out.metrics.raster_target = search.coverage_target;
    out.metrics.iterations = report.iterations;
    out.metrics.reached_target = report.reached_target;
    out.metrics.within_spill_limit =
        sums.outside_covers <= allowed_spill(layout_, options.search.spill_limit);
    out.metrics.spill_copies = report.spill_copies;
    out.metrics.open_set_full = ordering_.open_set_full;
    out.metrics.search_stopped = report.stopped;
    return Status::ok;
  }

  const Layout& layout() const { return layout_; }
  /// Entries at more than one phase: the capacity for them (1: the paper's anchors only).
  static constexpr bool kEntries = Capacity::entry_phases > 1;
  using Entries = StrokeEntries<Scalar, (kEntries ? Capacity::copies : 1), Capacity::entry_phases>;
  const Entries& entries() const { return entries_; }
  const Sprites& sprites() const { return sprites_; }
  /// The fewest copies the last plan() could have reached its target with (the required cells
  /// at the target over the largest footprint's whole cells, rounded up): when plan() refuses
  /// with over_capacity because this is more than Capacity::copies, the number a bench needs
  /// to hear.
  std::size_t copies_needed() const { return copies_needed_; }

  static std::size_t least_copies(const CoverageCounts& sums, std::int64_t largest_inner_cells,
                                  double raster_target) {
    const double required = static_cast<double>(sums.inside - sums.next_to_keep_out);
    const double largest = static_cast<double>(largest_inner_cells > 0 ? largest_inner_cells : 1);
    const double least = std::ceil(required * raster_target / largest - 1e-9);
    return least > 0.0 ? static_cast<std::size_t>(least) : 0;
  }

  /// By centre, the share of the allowed real shortfall the raster may leave uncovered:
  /// plan_judge at 1 mm finds the real shortfall of a layout up to about twice its raster's
  /// on the quality tables (the slivers at the copies' edges), so 0.4 keeps the target.
  static constexpr double kCentreShortfallShare = 0.4;

  /// The raster coverage for `target` of the real surface. Cells wiped whole: a guarantee,
  /// since uncovered real area is at most the uncovered cells' area and the inside cells' area
  /// A_cells is at least the real area A (a cell the table reaches is inside), so raster ≥
  /// 1 − (1 − target)·A/A_cells suffices (A: the outline's area less the keep-outs', a lower
  /// bound; for a mask region A = A_cells). By centre the raster samples the surface instead:
  /// it misses the slivers between copies' edges and the cells' centres, so it is asked for
  /// kCentreShortfallShare of the shortfall allowed (measured, docs/planner.md).
  static double raster_target(const RegionType& region, double target) {
    if (region.cover() == CellCover::centre) {
      return 1.0 - (1.0 - target) * kCentreShortfallShare;
    }
    const double cell = static_cast<double>(region.grid().cell_m);
    const double cells_area = static_cast<double>(region.inside_cells()) * cell * cell;
    if (region.outline().size() < 3 || !(cells_area > 0.0)) {
      return target;
    }
    double area = static_cast<double>(region.outline().signed_area());
    for (const auto& keep_out : region.keep_outs()) {
      area -= static_cast<double>(keep_out.signed_area());
    }
    const double ratio = area > 0.0 ? (area < cells_area ? area / cells_area : 1.0) : 1.0;
    return 1.0 - (1.0 - target) * ratio;
  }

 private:
  // The entry of every copy (choices_, by layout index) and the order with them, when the
  // options give the stroke's path; else every copy at phase 0, forward, in the anchors'
  // order. Kept only if it is cheaper than the anchors' order with phase-0 entries.
  Status choose_entries(const PlannerOptions<Scalar>& options) {
    const std::size_t n = layout_.size();
    for (std::size_t i = 0; i < n; ++i) {
      choices_[i] = EntryChoice{};
    }
    if constexpr (!kEntries) {
      return Status::ok;  // every copy from its anchor: no entry code on a board without them
    } else {
      return stroke_path_.empty() ? Status::ok : search_entries(options);
    }
  }

  Status search_entries(const PlannerOptions<Scalar>& options) {
    const std::size_t n = layout_.size();
    for (std::size_t i = 0; i < n; ++i) {  // the stroke was set (and checked) by plan()
      const auto& sprite = sprites_.sprite(layout_.copies()[i].sprite);
      WIPER_TRY(entries_.add_copy(anchors_[i], sprite.rotation_rad, sprite.scale,
                                  [&](const Point& p) { return !layout_.point_blocked(p); }));
    }
    // A transition's length while entries are searched: straight where it is clear; where
    // not, between two copies whose anchors' route went round a keep-out, the straight length
    // plus that detour (n·K² routes would cost more than the layout); else the router's (a
    // pair it cannot route costs a kilometre, so the anchors, always routable, win). The
    // result is then measured on the real routes.
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const Scalar detour = costs_.distance(i, j) - (anchors_[j] - anchors_[i]).norm();
        detours_[i * Capacity::copies + j] = detour > Scalar(0) ? detour : Scalar(0);
      }
    }
    auto routed_length = [&](const Point& a, const Point& b) {
      Scalar routed = Scalar(0);
      return router_.route(a, b, scratch_via_, routed) == Status::ok ? routed : Scalar(1000);
    };
    auto length = [&](const Point& a, const Point& b, std::size_t i, std::size_t j) {
      if (router_.clear(a, b)) {
        return (b - a).norm();
      }
      const Scalar detour =
          i != kNotACopy && j != kNotACopy ? detours_[i * Capacity::copies + j] : Scalar(0);
      return detour > Scalar(0) ? (b - a).norm() + detour : routed_length(a, b);
    };
    auto exact_length = [&](const Point& a, const Point& b, std::size_t, std::size_t) {
      return routed_length(a, b);  // straight where clear: the router's own first test
    };
    const EntryOptions<Scalar> entry_options{options.turn_cost_m, options.has_start, options.start,
                                             options.has_end, options.end};
    anchored_.order = ordering_.order;
    const Scalar anchored_cost =
        entries_.path_cost(anchored_.order.span(), std::span<const EntryChoice>(choices_.data(), n),
                           exact_length, entry_options);
    (void)order_and_enter(entries_, length, entry_options, costs_, astar_, ordering_,
                          std::span(choices_.data(), n));
    const Scalar cost =
        entries_.path_cost(ordering_.order.span(), std::span<const EntryChoice>(choices_.data(), n),
                           exact_length, entry_options);
    if (!(cost < anchored_cost)) {
      ordering_.order = anchored_.order;
      for (std::size_t i = 0; i < n; ++i) {
        choices_[i] = EntryChoice{};
      }
    }
    return Status::ok;
  }

  // The route from `from` to `to`: its waypoints appended to the plan, its length to `path`.
  Status append_route(const Point& from, const Point& to, Plan& out, double& path) {
    Scalar length = Scalar(0);
    WIPER_TRY(router_.route(from, to, scratch_via_, length));
    path += static_cast<double>(length);
    for (const Point& p : scratch_via_) {
      WIPER_TRY(out.via.push_back(p));
    }
    return Status::ok;
  }

  // The swept footprint's sprites and its path's (every cell the path passes through: centres
  // within half a diagonal), the path's hull the outline for the exact keep-out test.
  Status build_swept_sprites(const RegionType& region, const Point& anchor,
                             const PlannerOptions<Scalar>& options,
                             const SpriteOptions<Scalar>& sprite_options) {
    if constexpr (kSwept) {
      swept_path_.clear();
      for (const Point& p : options.swept_path) {
        WIPER_TRY(swept_path_.push_back(p - anchor));
      }
      // (A straight stroke's hull: a sliver of a triangle on its two ends.)
      const Status hull_status = hull_builder_.compute(swept_path_.span(), relative_);
      if (hull_status == Status::degenerate_input) {
        WIPER_TRY(sliver_around(swept_path_.span(), relative_));
      } else if (hull_status != Status::ok) {
        return hull_status;
      }
      const Scalar cell = region.grid().cell_m;
      WIPER_TRY(sprites_.build_swept(swept_path_.span(),
                                     options.tool_radius_m - options.tracking_margin_m,
                                     relative_.span(), cell, sprite_options));
      SpriteOptions<Scalar> path_options = sprite_options;
      path_options.cover = CellCover::centre;
      return path_sprites_.build_swept(swept_path_.span(), cell * Scalar(0.7071067811865476),
                                       relative_.span(), cell, path_options);
    } else {
      (void)region;
      (void)anchor;
      (void)options;
      (void)sprite_options;
      return Status::over_capacity;
    }
  }

  // A counter-clockwise triangle holding collinear `points` on its first edge: their two
  // extremes and a point a micrometre beside their middle.
  static Status sliver_around(std::span<const Point> points,
                              StaticVector<Point, Capacity::hull_vertices>& out) {
    Point low = points[0];
    Point high = points[0];
    for (const Point& p : points) {
      low = p.x() < low.x() || (p.x() == low.x() && p.y() < low.y()) ? p : low;
      high = p.x() > high.x() || (p.x() == high.x() && p.y() > high.y()) ? p : high;
    }
    const Point along = high - low;
    const Scalar length = along.norm();
    const Point side = length > Scalar(0) ? Point(-along.y(), along.x()) / length : Point(0, 1);
    out.clear();
    if (!(length > Scalar(0))) {  // one point: a micrometre triangle round it
      WIPER_TRY(out.push_back(low + Point(Scalar(-1e-6), Scalar(-1e-6))));
      WIPER_TRY(out.push_back(low + Point(Scalar(1e-6), Scalar(-1e-6))));
      return out.push_back(low + Point(Scalar(0), Scalar(1e-6)));
    }
    WIPER_TRY(out.push_back(low));
    WIPER_TRY(out.push_back(high));
    return out.push_back((low + high) / Scalar(2) + side * Scalar(1e-6));
  }

  StaticVector<Point, Capacity::hull_vertices> relative_;
  // A swept footprint's path relative to the anchor, its hull's builder and its path's sprites
  // (CoverageLayout::set_path_sprites): only in planners with spans to hold it (kSwept).
  struct NotSwept {};
  StaticVector<Point, kSwept ? Capacity::hull_vertices : 1> swept_path_;
  std::conditional_t<kSwept, ConvexHull<Scalar, Capacity::hull_vertices>, NotSwept> hull_builder_;
  Sprites sprites_;
  std::conditional_t<kSwept, Sprites, NotSwept> path_sprites_;
  Layout layout_;
  LayoutAnnealer<Layout, Capacity::copies, Capacity::sprite_rows * Capacity::sprite_rows> annealer_;
  LayoutGenetic<Layout, Capacity::copies> genetic_;
  TransitionRouter<Scalar, Capacity::outline_vertices, Capacity::keep_outs, Capacity::cells>
      router_;
  StaticVector<Point, Capacity::copies> anchors_;
  StaticVector<Point, Capacity::via> scratch_via_;
  TransitionCosts<Scalar, Capacity::copies> costs_;
  AStarOrdering<Scalar, Capacity::copies, Capacity::open_set> astar_;
  Ordering<Capacity::copies> ordering_;
  Ordering<Capacity::copies> anchored_;  // the anchors' order, while entries are tried
  StaticVector<Point, Capacity::entry_phases> stroke_path_;  // relative to the anchor
  Entries entries_;
  std::array<EntryChoice, Capacity::copies> choices_{};
  // The anchors' routes' detours round keep-outs, copy by copy (only with entries).
  std::array<Scalar, (Capacity::entry_phases > 1 ? Capacity::copies * Capacity::copies : 1)>
      detours_{};
  std::size_t copies_needed_ = 0;
};

}  // namespace wiper
