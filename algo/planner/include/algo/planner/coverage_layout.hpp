#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/static_vector.hpp"
#include "algo/planner/coverage_map.hpp"

namespace wiper {

/// Where one copy goes: its anchor on a cell centre and its sprite (rotation × scale).
struct CopyPlacement {
  std::int16_t column;
  std::int16_t row;
  std::uint16_t sprite;

  bool operator==(const CopyPlacement&) const = default;
};

/// A set of copies on the coverage map, kept valid: a copy that would touch a keep-out is
/// refused (keep_out_contact) and nothing changes. The test is exact: a copy whose raster
/// touches no cell near a keep-out is clear (those cells, Region::near_keep_out, hold
/// everything within the region's keep-out clearance); otherwise its polygon is tested against
/// the keep-out polygons, so a copy may run up to the clearance from a keep-out and wipe the
/// cells next to it. For a mask region the forbidden cells are the keep-outs. ERR includes the
/// wiped cells that fall off the grid, counted as spill like any cell outside the region (d₃
/// each).
/// The layout the annealer and the genetic optimiser both work on.
template <typename Sprites, typename Region, std::size_t MaxCells, std::size_t MaxCopies,
          std::size_t MaxRows>
class CoverageLayout {
 public:
  using Raster = typename Sprites::template Placed<MaxRows>;
  using Point = typename Sprites::Point;
  using Scalar = typename Point::Scalar;

  /// No copies, on `region`'s raster; `sprites` must outlive the layout.
  Status reset(const Region& region, const Sprites& sprites, const ErrorWeights& weights = {}) {
    WIPER_TRY(map_.reset(region, weights));
    region_ = &region;
    sprites_ = &sprites;
    path_sprites_ = nullptr;
    copies_.clear();
    off_grid_ = 0;
    has_keep_outs_ = false;
    has_blocked_ = false;
    has_cleared_ = false;  // another region or other sprites
    anchor_clearance_ = 0;
    for (int r = 0; r < region.grid().rows; ++r) {
      for (int c = 0; c < region.grid().columns; ++c) {
        has_keep_outs_ = has_keep_outs_ || region.near_keep_out(c, r);
        has_blocked_ = has_blocked_ || region.cell(c, r) == CellClass::blocked;
      }
    }
    return Status::ok;
  }

  /// over_capacity (MaxCopies reached), out_of_range (anchor off the grid, unknown sprite),
  /// keep_out_contact.
  Status add(const CopyPlacement& copy) {
    if (copies_.size() == MaxCopies) {
      return Status::over_capacity;
    }
    std::int32_t off_grid = 0;
    WIPER_TRY(rasterize(copy, scratch_, off_grid));
    if (anchor_blocked(copy) || (path_sprites_ != nullptr && path_off_table(copy)) ||
        touches_keep_out(copy, scratch_)) {
      return Status::keep_out_contact;
    }
    WIPER_TRY(map_.add(scratch_));
    off_grid_ += off_grid;
    return copies_.push_back(copy);
  }

  /// Removes copy i; the last copy takes its index. out_of_range for a bad index.
  Status remove(std::size_t i) {
    if (i >= copies_.size()) {
      return Status::out_of_range;
    }
    std::int32_t off_grid = 0;
    WIPER_TRY(rasterize(copies_[i], scratch_, off_grid));
    WIPER_TRY(map_.remove(scratch_));
    off_grid_ -= off_grid;
    copies_[i] = copies_[copies_.size() - 1];
    copies_.pop_back();
    return Status::ok;
  }

  /// How ERR would change if copy i moved to `to`, without moving it: the annealer's cheap
  /// test (most proposals are rejected, so nothing is written for them). Errors as move().
  Status move_delta(std::size_t i, const CopyPlacement& to, MoveDelta& delta) {
    if (i >= copies_.size()) {
      return Status::out_of_range;
    }
    if (!in_range(to)) {
      return Status::out_of_range;
    }
    const CopyPlacement& from = copies_[i];
    const auto& grid = region_->grid();
    const auto& a = sprites_->sprite(from.sprite);
    const auto& b = sprites_->sprite(to.sprite);
    if (path_sprites_ != nullptr && path_off_table(to)) {
      return Status::keep_out_contact;
    }
    // Keep-outs first: the raster test on the touched cells, the exact one only on contact.
    if (has_keep_outs_) {
      if (anchor_blocked(to)) {
        return Status::keep_out_contact;
      }
      bool near = path_sprites_ != nullptr;  // the path's test has no raster gate
      for (std::uint16_t k = 0; k < b.rows && !near; ++k) {
        const int row = to.row + b.first_row + k;
        if (row >= 0 && row < grid.rows) {
          const CellSpan outer = clip(sprites_->row(to.sprite, k).outer, to.column, grid.columns);
          near = map_.near_keep_out_in(row, outer.first, outer.end);
        }
      }
      if (near) {
        std::int32_t off_grid = 0;
        WIPER_TRY(rasterize(to, scratch_, off_grid));
        if (touches_keep_out(to, scratch_)) {
          return Status::keep_out_contact;
        }
      }
      cleared_ = to;  // move() need not test it again
      has_cleared_ = true;
    }
    // Row by row straight from the two sprites, no raster built (most proposals are refused).
    delta = MoveDelta{};
    const int a_first = from.row + a.first_row;
    const int b_first = to.row + b.first_row;
    const int first = std::max(0, std::min(a_first, b_first));
    const int end = std::min(grid.rows, std::max(a_first + a.rows, b_first + b.rows));
    std::int32_t a_on_grid = 0;
    std::int32_t b_on_grid = 0;
    for (int row = first; row < end; ++row) {
      const int ka = row - a_first;
      const int kb = row - b_first;
      if constexpr (Sprites::one_span_per_row) {  // convex sprites: each row its one span
        const CellSpan sa =
            ka >= 0 && ka < a.rows
                ? clip(sprites_->row(from.sprite, static_cast<std::uint16_t>(ka)).wiped,
                       from.column, grid.columns)
                : CellSpan{0, 0};
        const CellSpan sb =
            kb >= 0 && kb < b.rows
                ? clip(sprites_->row(to.sprite, static_cast<std::uint16_t>(kb)).wiped, to.column,
                       grid.columns)
                : CellSpan{0, 0};
        a_on_grid += sa.end - sa.first;
        b_on_grid += sb.end - sb.first;
        map_.row_delta(row, sa, sb, delta);
        continue;
      }
      const std::span<const CellSpan> ra =
          ka >= 0 && ka < a.rows ? sprites_->spans(from.sprite, static_cast<std::uint16_t>(ka))
                                 : std::span<const CellSpan>{};
      const std::span<const CellSpan> rb =
          kb >= 0 && kb < b.rows ? sprites_->spans(to.sprite, static_cast<std::uint16_t>(kb))
                                 : std::span<const CellSpan>{};
      a_on_grid += clip_row(ra, from.column, grid.columns, row_from_);
      b_on_grid += clip_row(rb, to.column, grid.columns, row_to_);
      map_.row_delta(row, row_from_.span(), row_to_.span(), delta);
    }
    const std::int32_t off_old = a.inner_cells - a_on_grid;
    const std::int32_t off_new = b.inner_cells - b_on_grid;
    delta.error += static_cast<std::int64_t>(map_.weights().outside) * (off_new - off_old);
    return Status::ok;
  }

  /// Moves copy i to `to`: out_of_range, keep_out_contact, and nothing changed.
  Status move(std::size_t i, const CopyPlacement& to) {
    if (i >= copies_.size()) {
      return Status::out_of_range;
    }
    std::int32_t off_new = 0;
    WIPER_TRY(rasterize(to, scratch_, off_new));
    // move_delta's exact test of this very placement stands (the keep-outs do not change).
    if ((path_sprites_ != nullptr && path_off_table(to)) ||
        (!(has_cleared_ && to == cleared_) &&
         (anchor_blocked(to) || touches_keep_out(to, scratch_)))) {
      return Status::keep_out_contact;
    }
    std::int32_t off_old = 0;
    WIPER_TRY(rasterize(copies_[i], previous_, off_old));
    WIPER_TRY(map_.move(previous_, scratch_));
    off_grid_ += off_new - off_old;
    copies_[i] = to;
    return Status::ok;
  }

  /// Replaces every copy with `copies` (a saved layout), in order. Errors as add(); on an error
  /// the layout holds the copies before the failing one.
  Status replace(std::span<const CopyPlacement> copies) {
    WIPER_TRY(map_.reset(*region_, map_.weights()));
    copies_.clear();
    off_grid_ = 0;
    for (const CopyPlacement& copy : copies) {
      WIPER_TRY(add(copy));
    }
    return Status::ok;
  }

  /// How much ERR would change if copy i were removed (nothing is changed).
  std::int64_t removal_delta(std::size_t i) {
    std::int32_t off_grid = 0;
    if (i >= copies_.size() || rasterize(copies_[i], scratch_, off_grid) != Status::ok) {
      return 0;
    }
    const std::int64_t before = map_.error();
    (void)map_.remove(scratch_);  // cannot fail: the copy is on the map
    const std::int64_t after = map_.error();
    (void)map_.add(scratch_);
    return after - before - static_cast<std::int64_t>(map_.weights().outside) * off_grid;
  }

  /// Other weights for ERR, the copies kept (CoverageMap::set_weights).
  Status set_weights(const ErrorWeights& weights) { return map_.set_weights(weights); }

  /// ERR (Eq. (11)) with the off-grid spill.
  std::int64_t error() const {
    return map_.error() + static_cast<std::int64_t>(map_.weights().outside) * off_grid_;
  }
  CoverageCounts counts() const {
    CoverageCounts sums = map_.counts();
    sums.outside_covers += off_grid_;
    return sums;
  }
  /// Share of the required cells covered (what the coverage target is about), [0, 1].
  double required_coverage() const { return wiper::required_coverage(map_.counts()); }

  /// Share of inside cells covered, [0, 1].
  double coverage() const {
    const CoverageCounts& sums = map_.counts();
    return sums.inside == 0
               ? 1.0
               : 1.0 - static_cast<double>(sums.uncovered) / static_cast<double>(sums.inside);
  }

  std::span<const CopyPlacement> copies() const { return copies_.span(); }
  std::size_t size() const { return copies_.size(); }
  const CoverageMap<MaxCells>& map() const { return map_; }
  const Region& region() const { return *region_; }
  const Sprites& sprites() const { return *sprites_; }

  /// Whether a placement's anchor is within the sprites' reach of the grid (and its sprite
  /// exists).
  bool in_range(const CopyPlacement& copy) const {
    const auto& grid = region_->grid();
    const int reach = sprites_->reach_cells();
    return copy.sprite < sprites_->size() && copy.column >= -reach && copy.row >= -reach &&
           copy.column < grid.columns + reach && copy.row < grid.rows + reach;
  }

  /// The raster of a placement (for tests and the planner's checks). The anchor may lie off
  /// the grid by up to the sprites' reach, so a copy can hang over the table's edge to wipe a
  /// strip between a keep-out and the edge; out_of_range beyond that.
  Status rasterize(const CopyPlacement& copy, Raster& out, std::int32_t& off_grid) const {
    if (!in_range(copy)) {
      return Status::out_of_range;
    }
    return sprites_->place(copy.sprite, copy.column, copy.row, region_->grid(), out, off_grid);
  }

  /// How far a copy's anchor must keep from every keep-out (0: no test of its own). The tool
  /// passes the anchor and transitions run between anchors, so a router keeping the tool's
  /// radius from keep-outs must find every anchor clear — and the footprint may not hold its
  /// anchor that deep: a learnt hull simplified to an inscribed polygon can leave the stroke's
  /// phase-0 point on or just outside its edge.
  void set_anchor_clearance(Scalar clearance) { anchor_clearance_ = clearance; }

  /// For a swept footprint: sprites of the stroke's path itself (the same rotations and
  /// scales, the cells the path passes through), each of which must lie on the table and
  /// within the arm's reach (not outside, not blocked) — the tool never leaves the surface, so
  /// the table's edge bounds the spill. A copy whose path would is refused (keep_out_contact).
  /// nullptr (reset()'s): no such test. `path` must outlive the layout.
  /// `overhang_cells`: how far (Chebyshev cells) the path may run off the table, off the grid
  /// too beside a cell where it may run.
  /// `keep_out_reach_m`: how far from its path the tool reaches (its radius and the tracking
  /// error): with path sprites, a copy touches a keep-out when its placed path comes that
  /// close (plus the region's clearance) — the exact test on the path, so a loop may pass round
  /// a keep-out.
  void set_path_sprites(const Sprites* path, int overhang_cells = 0,
                        Scalar keep_out_reach_m = Scalar(0)) {
    if constexpr (!kSwept) {  // one span a row: no swept footprint to hold to the table
      (void)path;
      (void)overhang_cells;
      (void)keep_out_reach_m;
      path_sprites_ = nullptr;
    } else {
      path_sprites_ = path;
      path_reach_ = keep_out_reach_m;
      path_overhang_ = overhang_cells < 0 ? 0 : overhang_cells;
      // Barred: beyond the arm's reach, or off the table with no table cell (inside or
      // forbidden) within the overhang (Chebyshev).
      const auto& grid = region_->grid();
      auto off = [this](int c, int r) {
        const CellClass kind = region_->cell(c, r);
        return kind == CellClass::outside || kind == CellClass::blocked;
      };
      path_bits_.clear();
      for (int r = 0; r < grid.rows; ++r) {
        for (int c = 0; c < grid.columns; ++c) {
          bool barred = region_->cell(c, r) == CellClass::blocked;
          if (region_->cell(c, r) == CellClass::outside) {
            barred = true;
            for (int dr = -path_overhang_; dr <= path_overhang_ && barred; ++dr) {
              for (int dc = -path_overhang_; dc <= path_overhang_ && barred; ++dc) {
                const int rr = r + dr;
                const int cc = c + dc;
                barred =
                    !(rr >= 0 && rr < grid.rows && cc >= 0 && cc < grid.columns) || off(cc, rr);
              }
            }
          }
          path_bits_.set(grid.index(c, r), barred);
        }
      }
    }
  }

  /// Whether the copy's stroke path leaves the table or the arm's reach (set_path_sprites).
  // (Out of line: swept footprints only; inlined, it cost hull plans 1 % on the M7.)
  [[gnu::noinline]] bool path_off_table(const CopyPlacement& copy) const {
    if (path_sprites_ == nullptr) {
      return false;
    }
    const auto& grid = region_->grid();
    const auto& sprite = path_sprites_->sprite(copy.sprite);
    for (std::uint16_t k = 0; k < sprite.rows; ++k) {
      const int row = copy.row + sprite.first_row + k;
      for (const CellSpan& span : path_sprites_->spans(copy.sprite, k)) {
        int first = span.first + copy.column;
        int end = span.end + copy.column;
        if (end <= first) {
          continue;
        }
        // Off the grid: within the overhang of the grid, and then as the cells it is beside.
        const int h = path_overhang_;
        if (row < -h || row >= grid.rows + h || first < -h || end > grid.columns + h) {
          return true;
        }
        const int r = row < 0 ? 0 : (row >= grid.rows ? grid.rows - 1 : row);
        first = first < 0 ? 0 : (first >= grid.columns ? grid.columns - 1 : first);
        end = end > grid.columns ? grid.columns : (end <= first ? first + 1 : end);
        if (path_bits_.any_in(grid.index(first, r), grid.index(end - 1, r))) {
          return true;
        }
      }
    }
    return false;
  }

  /// Whether the copy's anchor comes within the anchor clearance of a keep-out.
  bool anchor_blocked(const CopyPlacement& copy) const { return point_blocked(anchor_of(copy)); }

  /// Whether a point comes within the anchor clearance of a keep-out (where no transition may
  /// begin or end: the planner's test for a stroke's entry point too).
  bool point_blocked(const Point& p) const {
    if (!(anchor_clearance_ > Scalar(0))) {
      return false;
    }
    const Box<Scalar> point{p.x(), p.y(), p.x(), p.y()};
    for (const auto& keep_out : region_->keep_outs()) {
      if (keep_out.boxes_meet(keep_out.bounds(), point, anchor_clearance_) &&
          keep_out.squared_distance_to_segment(p, p) < anchor_clearance_ * anchor_clearance_) {
        return true;
      }
    }
    return false;
  }

  /// The world point of a copy's anchor: its cell's centre.
  Point anchor_of(const CopyPlacement& copy) const {
    const auto& grid = region_->grid();
    return Point(grid.origin_x + grid.cell_m * (static_cast<Scalar>(copy.column) + Scalar(0.5)),
                 grid.origin_y + grid.cell_m * (static_cast<Scalar>(copy.row) + Scalar(0.5)));
  }

  /// Whether the copy at `copy` (rasterised as `raster`) touches a keep-out.
  bool touches_keep_out(const CopyPlacement& copy, const Raster& raster) {
    if (has_keep_outs_ && path_sprites_ != nullptr) {
      return path_touches_keep_out(copy, raster);
    }
    if (!has_keep_outs_ || !map_.touches_near_keep_out(raster)) {
      return false;
    }
    if (region_->keep_outs().empty() || (has_blocked_ && map_.blocked_cells(raster) > 0)) {
      return true;  // no polygon to say where in the cell the obstacle is
    }
    if (sprites_->placed_hull(copy.sprite, anchor_of(copy), hull_) != Status::ok) {
      return true;
    }
    const auto clearance = region_->keep_out_clearance();
    for (const auto& keep_out : region_->keep_outs()) {
      if (keep_out.within(hull_.span(), clearance + sprites_->outline_margin())) {
        return true;
      }
    }
    return false;
  }

 private:
  static CellSpan clip(CellSpan span, int column, int columns) {
    return Sprites::shift_clip(span, column, columns);
  }

  // The path sprites' exact keep-out test: the placed path against every keep-out (no raster
  // gate: the tool reaches farther from the path than the wiped raster does).
  [[gnu::noinline]] bool path_touches_keep_out(const CopyPlacement& copy, const Raster& raster) {
    if (region_->keep_outs().empty()) {  // a mask: its forbidden cells, as the raster has them
      return map_.touches_near_keep_out(raster);
    }
    if (has_blocked_ && map_.blocked_cells(raster) > 0) {
      return true;
    }
    if (path_sprites_->placed_path(copy.sprite, anchor_of(copy), path_) != Status::ok) {
      return true;
    }
    const auto reach = region_->keep_out_clearance() + path_reach_;
    for (const auto& keep_out : region_->keep_outs()) {
      if (keep_out.path_within(path_.span(), reach)) {
        return true;
      }
    }
    return false;
  }

  // A sprite row's spans moved to `column` and clipped, the empty ones dropped; returns the
  // cells kept.
  template <typename Spans>
  static std::int32_t clip_row(std::span<const CellSpan> spans, int column, int columns,
                               Spans& out) {
    out.clear();
    std::int32_t cells = 0;
    for (const CellSpan& span : spans) {
      const CellSpan placed = clip(span, column, columns);
      if (placed.end > placed.first) {
        (void)out.push_back(placed);  // no more than the row holds
        cells += placed.end - placed.first;
      }
    }
    return cells;
  }

  // The scalars first: the members past the map's arrays are far from the object's address
  // (the M7's loads reach 4 KiB from a base register).
  const Region* region_ = nullptr;
  const Sprites* sprites_ = nullptr;
  const Sprites* path_sprites_ = nullptr;
  int path_overhang_ = 0;
  Scalar path_reach_ = Scalar(0);
  std::int64_t off_grid_ = 0;
  Scalar anchor_clearance_ = 0;
  CopyPlacement cleared_{};  // the last placement move_delta found clear of every keep-out
  bool has_cleared_ = false;
  bool has_keep_outs_ = false;  // when no cell is near a keep-out, moves skip its test
  bool has_blocked_ = false;    // when no cell is blocked, the contact test skips that count
  // The swept footprint's (sprites of one span a row hold none: a cell of each, unused).
  static constexpr bool kSwept = !Sprites::one_span_per_row;
  StaticVector<CopyPlacement, MaxCopies> copies_;
  Raster scratch_;
  Raster previous_;
  StaticVector<CellSpan, kSwept ? Sprites::max_sprite_spans : 1> row_from_;  // move_delta's
  StaticVector<CellSpan, kSwept ? Sprites::max_sprite_spans : 1> row_to_;
  StaticVector<typename Sprites::Point, Sprites::max_vertices> hull_;
  StaticVector<typename Sprites::Point, kSwept ? Sprites::max_vertices : 1> path_;
  CellBits<kSwept ? MaxCells : 1> path_bits_;  // where the path may not go (set_path_sprites)
  CoverageMap<MaxCells> map_;
};

}  // namespace wiper
