#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/planner/coverage_layout.hpp"
#include "algo/planner/footprint_sprites.hpp"
#include "algo/planner/layout_annealing.hpp"
#include "algo/planner/layout_genetic.hpp"
#include "algo/planner/ordering.hpp"
#include "algo/planner/region.hpp"
#include "algo/planner/transition_routes.hpp"

namespace wiper {

/// Static capacities of one planner instantiation (every array is sized from these).
template <std::size_t Cells, std::size_t Copies, std::size_t OutlineVertices = 64,
          std::size_t KeepOuts = 8, std::size_t HullVertices = 64, std::size_t SpriteRows = 64,
          std::size_t Sprites = 256, std::size_t Via = 512, std::size_t OpenSet = 4096>
struct PlannerCapacity {
  static constexpr std::size_t cells = Cells;
  static constexpr std::size_t copies = Copies;
  static constexpr std::size_t outline_vertices = OutlineVertices;
  static constexpr std::size_t keep_outs = KeepOuts;
  static constexpr std::size_t hull_vertices = HullVertices;
  static constexpr std::size_t sprite_rows = SpriteRows;  ///< rows of one placed footprint
  static constexpr std::size_t sprites = Sprites;         ///< rotations × scales
  static constexpr std::size_t pool_rows = Sprites * SpriteRows;
  static constexpr std::size_t via = Via;           ///< transition waypoints, all together
  static constexpr std::size_t open_set = OpenSet;  ///< the ordering A*'s open set
};

/// Which optimiser lays the copies out. Annealing is the default: on the same error and time
/// it reaches lower ERR than the genetic optimiser (docs/planner.md, "SA against GA").
enum class LayoutOptimizer : std::uint8_t { annealing, genetic };

template <typename Scalar>
struct PlannerOptions {
  LayoutOptimizer optimizer = LayoutOptimizer::annealing;  ///< genetic needs search.fixed_copies
  SpriteOptions<Scalar> sprites{};
  LayoutSearchOptions search{};  ///< coverage_target here is on the real surface, see below
  ErrorWeights weights{};
  Scalar tool_radius_m = Scalar(0);  ///< the footprint is grown by it; routes keep it clear
  Scalar gamma_m = Scalar(0);        ///< Eq. (12)'s γ; 0: the shortest transition (admissible)
  bool has_start = false;            ///< the tool's position, where the path begins
  Point2<Scalar> start{Scalar(0), Scalar(0)};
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
  double path_length_m = 0.0;  ///< start (if given) and every transition, routes included
  double raster_target = 0.0;  ///< the raster coverage that guarantees the requested one
  std::uint64_t iterations = 0;
  bool reached_target = false;
  bool open_set_full = false;   ///< the ordering's A* finished greedily (then polished)
  bool search_stopped = false;  ///< the progress callback ended the search (time budget)
};

/// One copy in execution order: H of Eq. (7) as anchor, rotation and scale, and the waypoints
/// of the transition into it (via[first_via … first_via + via_count)).
template <typename Scalar>
struct PlannedCopy {
  CopyPlacement cell;
  Point2<Scalar> anchor;  ///< world metres: where the stroke's anchor point goes
  Scalar rotation_rad;
  Scalar scale;
  std::uint16_t first_via;
  std::uint16_t via_count;
};

template <typename Scalar, typename Capacity>
struct WipingPlan {
  StaticVector<PlannedCopy<Scalar>, Capacity::copies> copies;
  StaticVector<Point2<Scalar>, Capacity::via> via;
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
  using Sprites = FootprintSprites<Scalar, Capacity::hull_vertices, Capacity::sprites,
                                   Capacity::pool_rows, Capacity::sprite_rows>;
  using Layout = CoverageLayout<Sprites, RegionType, Capacity::cells, Capacity::copies,
                                Capacity::sprite_rows + 2>;
  using Plan = WipingPlan<Scalar, Capacity>;
  using Point = Point2<Scalar>;

  /// Plans `region` for the stroke whose one-period convex footprint is `hull` (stroke
  /// coordinates, counter-clockwise), placed by `anchor` (the stroke's point at phase 0: the
  /// tool passes it at every phase wrap, so transitions run between anchors).
  /// Errors (the plan is then untouched): those of the sprites, the search options, the
  /// ordering and the routes (unreachable: keep-outs cut the copies apart), over_capacity (also
  /// when the table needs more copies of this footprint than the capacity: copies_needed()).
  Status plan(const RegionType& region, std::span<const Point> hull, const Point& anchor,
              const PlannerOptions<Scalar>& options, Plan& out) {
    if (!is_finite(anchor.x()) || !is_finite(anchor.y()) || !is_finite(options.gamma_m) ||
        !is_finite(options.start.x()) || !is_finite(options.start.y())) {
      return Status::non_finite_input;
    }
    if (options.gamma_m < Scalar(0)) {
      return Status::out_of_range;
    }
    if (hull.size() > Capacity::hull_vertices) {
      return Status::over_capacity;
    }
    WIPER_TRY(validate(options.search));
    relative_.clear();
    for (const Point& p : hull) {
      WIPER_TRY(relative_.push_back(p - anchor));
    }
    WIPER_TRY(sprites_.build(relative_.span(), region.grid().cell_m, options.sprites));
    // The anchor is on the tool's path, a tool radius inside the footprint, which keeps the
    // region's clearance from keep-outs: routes keep the radius and half the clearance.
    const Scalar route_clearance = options.tool_radius_m + region.keep_out_clearance() / Scalar(2);
    WIPER_TRY(router_.build(region, route_clearance));
    WIPER_TRY(layout_.reset(region, sprites_, options.weights));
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
        }));
    WIPER_TRY(routed);
    const Scalar gamma = options.gamma_m > Scalar(0) ? options.gamma_m : shortest;
    WIPER_TRY(order_copies(costs_, gamma, astar_, ordering_));

    // The plan, in execution order, with the waypoints of each transition.
    out.copies.clear();
    out.via.clear();
    double path = 0.0;
    for (std::size_t k = 0; k < ordering_.order.size(); ++k) {
      const std::size_t i = ordering_.order[k];
      const CopyPlacement& copy = layout_.copies()[i];
      const auto& sprite = sprites_.sprite(copy.sprite);
      PlannedCopy<Scalar> planned{copy,
                                  anchors_[i],
                                  sprite.rotation_rad,
                                  sprite.scale,
                                  static_cast<std::uint16_t>(out.via.size()),
                                  0};
      if (k > 0 || options.has_start) {
        const Point from = k > 0 ? anchors_[ordering_.order[k - 1]] : options.start;
        Scalar length = Scalar(0);
        WIPER_TRY(router_.route(from, anchors_[i], scratch_via_, length));
        path += static_cast<double>(length);
        for (const Point& p : scratch_via_) {
          WIPER_TRY(out.via.push_back(p));
        }
        planned.via_count = static_cast<std::uint16_t>(scratch_via_.size());
      }
      WIPER_TRY(out.copies.push_back(planned));
    }
    const CoverageCounts sums = layout_.counts();
    const double inside = sums.inside > 0 ? static_cast<double>(sums.inside) : 1.0;
    out.metrics.coverage = layout_.coverage();
    out.metrics.required_coverage = layout_.required_coverage();
    out.metrics.overlap = static_cast<double>(sums.extra) / inside;
    out.metrics.spill = static_cast<double>(sums.outside_covers) / inside;
    out.metrics.err = layout_.error();
    out.metrics.path_length_m = path;
    out.metrics.raster_target = search.coverage_target;
    out.metrics.iterations = report.iterations;
    out.metrics.reached_target = report.reached_target;
    out.metrics.open_set_full = ordering_.open_set_full;
    out.metrics.search_stopped = report.stopped;
    return Status::ok;
  }

  const Layout& layout() const { return layout_; }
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

  /// The raster coverage that guarantees `target` of the real surface: uncovered real area is
  /// at most the uncovered cells' area, and the inside cells' area A_cells is at least the
  /// real area A (a cell the table reaches is inside), so raster ≥ 1 − (1 − target)·A/A_cells
  /// suffices. A is the outline's area less the keep-outs' (a lower bound); for a mask region
  /// (no outline) A = A_cells.
  static double raster_target(const RegionType& region, double target) {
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
  StaticVector<Point, Capacity::hull_vertices> relative_;
  Sprites sprites_;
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
  std::size_t copies_needed_ = 0;
};

}  // namespace wiper
