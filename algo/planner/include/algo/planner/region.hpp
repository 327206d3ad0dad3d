#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/result.hpp"
#include "algo/geometry/convex_raster.hpp"
#include "algo/geometry/grid.hpp"
#include "algo/geometry/polygon.hpp"

namespace wiper {

/// What a raster cell of the table is to the planner.
enum class CellClass : std::uint8_t {
  outside = 0,    ///< off the region: wiping it is spill (the paper's R̄, a soft cost)
  inside = 1,     ///< to be wiped (the paper's R)
  forbidden = 2,  ///< touches a keep-out (a vase, a laptop): no copy may touch it, ever
  /// Forbidden with no polygon to test a copy against exactly (beyond the arm's reach): a copy
  /// touching it at all is refused.
  blocked = 3,
  /// On the table and wiped already (a re-wipe plans only what a wipe missed): a copy may cover
  /// it, at no cost, and need not.
  wiped = 4,
};

/// Whether no copy may touch the cell (a keep-out's, or blocked).
inline bool is_forbidden(CellClass kind) {
  return kind == CellClass::forbidden || kind == CellClass::blocked;
}

/// How a region is rasterised.
template <typename Scalar>
struct RegionOptions {
  /// The paper's 100×100 raster, along the longer side of the outline's and keep-outs' box.
  int cells_along_longer_side = 100;
  Scalar margin_m = Scalar(0);  ///< grid beyond the outline, so spill past the edge counts
  /// How far a copy must keep from a keep-out: a cell this close to one is forbidden, and the
  /// planner's exact test keeps each copy's polygon this far away (a sponge grazing a laptop
  /// touches it).
  Scalar keep_out_clearance_m = Scalar(0.001);
  /// What a copy wipes, and so which cells are the table: by centre, a cell is inside when the
  /// table holds its centre; whole, when the table reaches into it at all (then covering every
  /// inside cell whole covers the real surface, its edge included). By centre on a table
  /// without keep-outs: no rim lost to the model (docs/planner.md). Whole cells with keep-outs:
  /// beside one, the slivers no convex copy closes (scallops) pass a centre sample unseen, so
  /// the search would stop short of them; the whole rule sees them.
  CellCover cover = CellCover::centre;
  CellCover cover_with_keep_outs = CellCover::whole;
  /// Inside cells this much farther than a cell from a keep-out (its clearance beyond) are best
  /// effort too: where the copies' footprint cannot reach (a swept footprint's path keeps the
  /// tool and its tracking error clear, it wipes less). >= 0.
  Scalar best_effort_band_m = Scalar(0);
};

/// The table region on a raster: a cell is to be wiped by RegionOptions::cover (the table holds
/// its centre, or reaches into it at all), and a cell a keep-out touches at all, even along its
/// border, is near it (so a copy touching no such cell keeps clear of the real keep-out); by
/// centre it is forbidden only with its centre within the clearance, else wiped like any. MaxCells
/// bounds the raster; the cell classes live in the object (no heap).
template <typename Scalar, std::size_t MaxVertices, std::size_t MaxKeepOuts, std::size_t MaxCells>
class Region {
 public:
  using Outline = Polygon<Scalar, MaxVertices>;
  using Point = typename Outline::Point;

  /// From an outline and keep-out polygons (metres). Errors, and nothing made: those of
  /// Polygon::create for any polygon (too_few_vertices, self_intersecting, zero_area,
  /// non_finite_input, over_capacity), over_capacity for more than MaxKeepOuts keep-outs or a
  /// raster of more than MaxCells, outside_region for a keep-out that does not touch the
  /// outline, out_of_range for bad options.
  static Status from_polygons(std::span<const Point> outline,
                              std::span<const std::span<const Point>> keep_outs,
                              const RegionOptions<Scalar>& options, Region& region) {
    Result<Outline> table = Outline::create(outline);
    if (!table.ok()) {
      return table.status();
    }
    if (keep_outs.size() > MaxKeepOuts) {
      return Status::over_capacity;
    }
    // The grid spans the outline and every keep-out, so a keep-out reaching past the table's
    // edge still forbids the cells a spilling copy would touch.
    Box<Scalar> extent = table->bounds();
    for (std::size_t k = 0; k < keep_outs.size(); ++k) {  // validate all before changing anything
      Result<Outline> obstacle = Outline::create(keep_outs[k]);
      if (!obstacle.ok()) {
        return obstacle.status();
      }
      if (!table->touches_polygon(obstacle->vertices())) {
        return Status::outside_region;
      }
      const Box<Scalar> box = obstacle->bounds();
      extent = {std::min(extent.min_x, box.min_x), std::min(extent.min_y, box.min_y),
                std::max(extent.max_x, box.max_x), std::max(extent.max_y, box.max_y)};
    }
    Result<GridGeometry<Scalar>> grid =
        GridGeometry<Scalar>::covering(extent, options.cells_along_longer_side, options.margin_m);
    if (!grid.ok()) {
      return grid.status();
    }
    if (grid->cells() > MaxCells) {
      return Status::over_capacity;
    }
    if (!is_finite(options.keep_out_clearance_m) || !is_finite(options.best_effort_band_m)) {
      return Status::non_finite_input;
    }
    if (options.keep_out_clearance_m < Scalar(0) || options.best_effort_band_m < Scalar(0)) {
      return Status::out_of_range;
    }
    const Scalar band = options.best_effort_band_m;
    region.grid_ = *grid;
    region.clearance_ = options.keep_out_clearance_m;
    const CellCover cover = keep_outs.empty() ? options.cover : options.cover_with_keep_outs;
    region.cover_ = cover;
    region.outline_ = *table;
    region.keep_outs_.clear();
    for (const std::span<const Point> keep_out : keep_outs) {
      WIPER_TRY(region.keep_outs_.push_back(Outline::create(keep_out).value()));
    }
    region.inside_cells_ = 0;
    for (int row = 0; row < grid->rows; ++row) {
      for (int column = 0; column < grid->columns; ++column) {
        const Box<Scalar> cell = grid->cell_box(column, row);
        // Wipeable if the table reaches into the cell's interior (an outline edge lying on
        // the cell's border adds nothing to wipe); forbidden on any contact at all.
        const Scalar shrink = grid->cell_m * Scalar(1e-9);
        const Box<Scalar> interior{cell.min_x + shrink, cell.min_y + shrink, cell.max_x - shrink,
                                   cell.max_y - shrink};
        const Point centre{(cell.min_x + cell.max_x) / Scalar(2),
                           (cell.min_y + cell.max_y) / Scalar(2)};
        const bool on_table =
            cover == CellCover::centre ? table->contains(centre) : table->touches(interior);
        CellClass kind = on_table ? CellClass::inside : CellClass::outside;
        const Scalar c = options.keep_out_clearance_m;
        const Box<Scalar> near{cell.min_x - c, cell.min_y - c, cell.max_x + c, cell.max_y + c};
        // By centre a cell the keep-out (and its clearance) only grazes is still wiped where a
        // copy covers its centre: forbidden only with the centre that close; it stays near the
        // keep-out, so a copy touching it is tested against the polygon exactly.
        const Box<Scalar> centre_near{centre.x() - c, centre.y() - c, centre.x() + c,
                                      centre.y() + c};
        bool near_keep_out = false;
        // Best effort: within a cell more, where a convex copy that covers the cell whole and
        // keeps the clearance may not exist (along a straight keep-out edge, copies of a
        // rounded stroke leave scallops that only much overlap would close).
        const Scalar q = c + grid->cell_m + band;
        const Box<Scalar> close{cell.min_x - q, cell.min_y - q, cell.max_x + q, cell.max_y + q};
        bool best_effort = false;
        for (const Outline& obstacle : region.keep_outs_) {
          if (obstacle.touches(near)) {
            near_keep_out = true;
            if (cover == CellCover::whole || obstacle.touches(centre_near)) {
              kind = CellClass::forbidden;
            }
          }
          best_effort = best_effort || obstacle.touches(close);
        }
        region.classes_[grid->index(column, row)] = kind;
        region.flags_[grid->index(column, row)] =
            static_cast<std::uint8_t>((kind == CellClass::inside && best_effort ? kBestEffort : 0) |
                                      (near_keep_out ? kNearKeepOut : 0));
        region.inside_cells_ += kind == CellClass::inside ? 1 : 0;
      }
    }
    return Status::ok;
  }

  /// From a raster mask given directly (a camera's dirt map): one byte per cell, row by row
  /// from the origin, 0 outside / 1 to wipe / 2 forbidden. Errors, and nothing made:
  /// out_of_range (sizes or cell size <= 0, a byte above 2), non_finite_input,
  /// degenerate_input (mask size is not columns × rows), over_capacity, zero_area (nothing to
  /// wipe).
  static Status from_mask(int columns, int rows, Scalar cell_m, Scalar origin_x, Scalar origin_y,
                          std::span<const std::uint8_t> mask, Region& region) {
    if (!is_finite(cell_m) || !is_finite(origin_x) || !is_finite(origin_y)) {
      return Status::non_finite_input;
    }
    if (columns <= 0 || rows <= 0 || !(cell_m > Scalar(0)) || columns > 4096 || rows > 4096) {
      return Status::out_of_range;
    }
    const GridGeometry<Scalar> grid{origin_x, origin_y, cell_m, columns, rows};
    if (grid.cells() > MaxCells) {
      return Status::over_capacity;
    }
    if (mask.size() != grid.cells()) {
      return Status::degenerate_input;
    }
    std::size_t inside = 0;
    bool any_forbidden = false;
    for (const std::uint8_t value : mask) {
      if (value > 2) {
        return Status::out_of_range;
      }
      inside += value == 1 ? 1 : 0;
      any_forbidden = any_forbidden || value == 2;
    }
    if (inside == 0) {
      return Status::zero_area;
    }
    region.grid_ = grid;
    region.outline_ = Outline();
    region.keep_outs_.clear();
    region.clearance_ = Scalar(0);
    // A mask's cells are the table; beside forbidden cells whole cells, as beside keep-outs.
    region.cover_ = any_forbidden ? CellCover::whole : CellCover::centre;
    region.inside_cells_ = inside;
    for (std::size_t i = 0; i < mask.size(); ++i) {
      region.classes_[i] = static_cast<CellClass>(mask[i]);
    }
    // Without polygons, best effort means beside a forbidden cell.
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < columns; ++c) {
        bool beside = false;
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int nc = c + dc;
            const int nr = r + dr;
            beside = beside || (nc >= 0 && nr >= 0 && nc < columns && nr < rows &&
                                mask[grid.index(nc, nr)] == 2);
          }
        }
        region.flags_[grid.index(c, r)] = mask[grid.index(c, r)] == 1 && beside ? kBestEffort : 0;
      }
    }
    return Status::ok;
  }

  /// Forbids a cell after the fact (the arm cannot reach it, say): no copy may touch it, an
  /// inside cell leaves what is to be wiped, and the inside cells beside it become best effort.
  /// out_of_range (nothing changed) for a cell off the grid.
  Status forbid(int column, int row) { return exclude(column, row, CellClass::forbidden); }
  /// As forbid(), but the cell is blocked: no polygon says where in it the obstacle is (the
  /// arm's reach), so a copy touching it at all is refused.
  Status block(int column, int row) { return exclude(column, row, CellClass::blocked); }

  /// An inside cell wiped already (a re-wipe's region: the cells a wipe missed stay inside)
  /// becomes CellClass::wiped, out of what is to be wiped and free to cover; any other cell is
  /// left as it is. out_of_range (nothing changed) for a cell off the grid.
  Status mark_wiped(int column, int row) {
    if (column < 0 || row < 0 || column >= grid_.columns || row >= grid_.rows) {
      return Status::out_of_range;
    }
    const std::size_t at = grid_.index(column, row);
    if (classes_[at] == CellClass::inside) {
      classes_[at] = CellClass::wiped;
      flags_[at] = static_cast<std::uint8_t>(flags_[at] & ~kBestEffort);
      --inside_cells_;
    }
    return Status::ok;
  }

 private:
  Status exclude(int column, int row, CellClass kind) {
    if (column < 0 || row < 0 || column >= grid_.columns || row >= grid_.rows) {
      return Status::out_of_range;
    }
    const std::size_t at = grid_.index(column, row);
    if (classes_[at] == CellClass::inside) {
      --inside_cells_;
    }
    if (classes_[at] == CellClass::blocked) {
      return Status::ok;  // the stronger class stays
    }
    classes_[at] = kind;
    flags_[at] = static_cast<std::uint8_t>(flags_[at] & ~kBestEffort);
    for (int r = row - 1; r <= row + 1; ++r) {
      for (int c = column - 1; c <= column + 1; ++c) {
        if (c >= 0 && r >= 0 && c < grid_.columns && r < grid_.rows &&
            classes_[grid_.index(c, r)] == CellClass::inside) {
          flags_[grid_.index(c, r)] |= kBestEffort;
        }
      }
    }
    return Status::ok;
  }

 public:
  const GridGeometry<Scalar>& grid() const { return grid_; }
  CellClass cell(int column, int row) const { return classes_[grid_.index(column, row)]; }
  /// An inside cell so close to a keep-out (its clearance and a cell) that covering it whole
  /// may be impossible: wiped where the copies can, outside the coverage target.
  bool best_effort(int column, int row) const {
    return (flags_[grid_.index(column, row)] & kBestEffort) != 0;
  }
  /// Forbidden, or touched by a keep-out grown by the clearance (by centre an inside cell may
  /// be): a copy touching such a cell is tested against the keep-outs' polygons.
  bool near_keep_out(int column, int row) const {
    const std::size_t at = grid_.index(column, row);
    return is_forbidden(classes_[at]) || (flags_[at] & kNearKeepOut) != 0;
  }
  std::size_t inside_cells() const { return inside_cells_; }
  /// The geometry the raster came from (empty for a region made from a mask).
  const Outline& outline() const { return outline_; }
  std::span<const Outline> keep_outs() const { return keep_outs_.span(); }
  /// The clearance copies keep from keep-outs (0 for a mask region).
  Scalar keep_out_clearance() const { return clearance_; }
  /// The rule the cells were classified by: the sprites must count by the same.
  CellCover cover() const { return cover_; }

 private:
  GridGeometry<Scalar> grid_{};
  Outline outline_;
  StaticVector<Outline, MaxKeepOuts> keep_outs_;
  Scalar clearance_ = Scalar(0);
  CellCover cover_ = CellCover::centre;
  std::size_t inside_cells_ = 0;
  std::array<CellClass, MaxCells> classes_{};
  static constexpr std::uint8_t kBestEffort = 1;
  static constexpr std::uint8_t kNearKeepOut = 2;
  std::array<std::uint8_t, MaxCells> flags_{};  ///< kBestEffort | kNearKeepOut per cell
};

}  // namespace wiper
