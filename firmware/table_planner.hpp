#pragma once

#include <cstddef>
#include <cstdint>

#include "algo/control/reach_check.hpp"
#include "algo/planner/reach_mask.hpp"
#include "algo/planner/wiping_planner.hpp"
#include "stored_data.hpp"
#include "wiped_record.hpp"

namespace wiper::firmware {

/// A table to plan, as the bench sends it (table-plane metres).
struct TableRequest {
  using Polygon = StaticVector<Point2<float>, kMaxKeepOutVertices>;
  using Outline = StaticVector<Point2<float>, kMaxOutlineVertices>;
  Outline outline;
  StaticVector<Polygon, kMaxKeepOuts> keep_outs;
  std::uint32_t seed = 1;
  std::uint64_t iterations = kUnboundedIterations;  ///< an upper bound (the search ends itself)
  float coverage = 0.995f;
  /// The tool's contact radius (`tool R`): 0 plans the paper's footprint, the hull of the tool
  /// point's path; above 0 the area the tool's disc sweeps along it (FootprintModel::swept).
  float tool_radius_m = 0.0f;
  /// The board's clock (board::now_ns; none: no time budget) and the most the search may take
  /// by it: then the best plan so far stands (metrics.search_stopped).
  std::uint64_t (*clock_ns)() = nullptr;
  std::uint32_t budget_ms = 60000;
  /// Called as the search progresses (every few thousand moves; optional): the main loop's
  /// sign of life for the watchdog (MainLoopWatch) through a plan's seconds.
  void (*alive)() = nullptr;
  /// A re-wipe: the record of what the last wipe of this table wiped (made over this table's
  /// raster, WipedRecord::begin on region()); only the cells it shows missed, or beside a missed
  /// sample, are to be wiped, with copies of 0.3 to 1.3 (spots of a few cells).
  const WipedRecord* rewipe = nullptr;
};

struct TablePlanReport {
  PlanMetrics metrics{};
  int columns = 0;
  int rows = 0;
  float cell_m = 0.0f;
  float unreachable = 0.0f;  ///< the fraction of the region's cells beyond the arm's reach
};

/// PLAN (§III-A/B) on the board: the region rastered within kMaxCells, the planner's layout,
/// routes and order for the stroke's footprint, copied into a Plan. The footprint: with no
/// tool (radius 0) the tool point's hull over one period, as in the paper; with one, what its
/// disc sweeps along the stroke's path, less a tracking margin (as `wipe plan --footprint
/// swept`, entered at the anchor). Every buffer is a member (about 70 KiB): one static planner,
/// run from the background.
class TablePlanner {
 public:
  /// The sprites' pool: 12 rotations × 3 scales of a hull at most 16 rows each, or 8 × 3 of a
  /// swept footprint at most 24 rows each (a finer raster: its edge is what the tool misses).
  struct Sprites {
    int rotations;
    int scales;
    std::size_t rows;
  };
  static constexpr Sprites kHullSprites{12, 3, 16};
  static constexpr Sprites kSweptSprites{8, 3, 24};
  using Capacity = PlannerCapacity<kMaxCells, kMaxCopies, kMaxOutlineVertices, kMaxKeepOuts,
                                   kMaxHullVertices, kSweptSprites.rows, 36, kMaxVia, 256, 1,
                                   kMaxSpansPerRow, std::size_t{36} * 16>;
  static_assert(kHullSprites.rows <= Capacity::sprite_rows &&
                    static_cast<std::size_t>(kHullSprites.rotations) *
                            static_cast<std::size_t>(kHullSprites.scales) * kHullSprites.rows <=
                        Capacity::pool_rows &&
                    static_cast<std::size_t>(kSweptSprites.rotations) *
                            static_cast<std::size_t>(kSweptSprites.scales) * kSweptSprites.rows <=
                        Capacity::pool_rows,
                "every sprite at its most rows fits the pool");
  using Planner = WipingPlanner<float, Capacity>;

  using Reach = ReachCheck<float, 7>;

  /// The region's and the planner's errors pass through (the region's polygon errors,
  /// outside_region, unreachable, keep_out_contact, over_capacity); `out` is written only on ok.
  /// `start`: where the tool is (the path begins there). The raster's cells the arm cannot
  /// reach (`reach`, at their corners) are forbidden like a keep-out: the rest of the region is
  /// planned and the report says how much was beyond reach; unreachable if all of it is. Then
  /// the arm must reach what it will follow, in order: each transit's waypoints and each copy's
  /// footprint vertices; else unreachable. unreachable_at() tells a point it could not reach.
  /// A re-wipe (TableRequest::rewipe): invalid_state for a record not of this table's raster,
  /// empty_input when it shows nothing missed.
  Result<TablePlanReport> plan(const TableRequest& table, const Primitive& primitive,
                               const Point2<float>& start, const Reach& reach, Plan& out);

  /// The last plan's raster (after plan() returned ok: what WipedRecord::begin records over).
  const Planner::RegionType& region() const { return region_; }
  /// The band round each keep-out a swept footprint keeps clear of (not wanted): two tracking
  /// margins.
  static float keep_out_band_m(float tool_radius_m);
  /// The arm's tracking error a swept footprint allows for: 5 mm, at most half the radius.
  static float tracking_margin_m(float tool_radius_m);
  /// Cells to wipe in the last re-wipe (0 for a plan of the table).
  std::size_t rewipe_cells() const { return rewipe_cells_; }

  /// After `plan` failed with unreachable on the arm's reach: the table point.
  const Point2<float>& unreachable_at() const { return unreachable_at_; }
  /// The fewest copies the last table needed (WipingPlanner::copies_needed): the number to tell
  /// when plan() refused it with over_capacity.
  std::size_t copies_needed() const { return planner_.copies_needed(); }
  static constexpr std::size_t kCopyCapacity = Capacity::copies;

  /// The cells along the longer side that keep a w × h box within kMaxCells and a stroke of
  /// diameter `stroke_m` within `sprite_rows` rows (the paper's 100 at most).
  static int cells_along_longer_side(float width_m, float height_m, float stroke_m,
                                     std::size_t sprite_rows);
  static constexpr float kMaxScale = 1.3f;             ///< the paper's s ∈ [0.9, 1.3]
  static constexpr std::size_t kMaxGridColumns = 100;  ///< cells_along_longer_side's most

 private:
  Status block_cells_beyond_reach(const Reach& reach, const Box<float>& path_box);
  Status keep_missed_cells(const WipedRecord& record);

  struct PlanDeadline {
    std::uint64_t (*clock_ns)() = nullptr;
    std::uint64_t deadline_ns = 0;
    void (*alive)() = nullptr;
  };

  Planner::RegionType region_;
  StaticVector<Point2<float>, kMaxHullVertices> swept_path_;  // a swept footprint's
  Planner planner_;
  Planner::Plan result_;
  Point2<float> unreachable_at_ = Point2<float>::Zero();
  PlanDeadline deadline_{};
  std::size_t rewipe_cells_ = 0;
};

}  // namespace wiper::firmware
