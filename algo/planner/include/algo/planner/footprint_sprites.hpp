#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/geometry/convex_raster.hpp"
#include "algo/geometry/footprint_raster.hpp"
#include "algo/geometry/swept_raster.hpp"

namespace wiper {

/// Which rotations and scales of the footprint the planner may use (the H of Eq. (7) per copy).
template <typename Scalar>
struct SpriteOptions {
  int rotations = 36;              ///< θ = 2π·k / rotations, k = 0 … rotations − 1
  int scales = 5;                  ///< s evenly from min_scale to max_scale
  Scalar min_scale = Scalar(0.9);  ///< the paper's range, s ∈ [0.9, 1.3]
  Scalar max_scale = Scalar(1.3);
  /// What a copy wipes on the raster (the planner takes it from the region, which is
  /// classified by the same rule).
  CellCover cover = CellCover::centre;
};

/// One row of a sprite: columns relative to the anchor's column.
struct SpriteRow {
  CellSpan outer;  ///< the extent of the cells touched
  /// Its wiped cells (SpriteOptions::cover): with one span a row (a convex footprint's sprites)
  /// the span itself; else {first, count}: `count` spans of the span pool from the sprite's
  /// first_span + first.
  CellSpan wiped;
};

/// A pre-rasterised copy of the footprint at one rotation and scale, anchored at the centre of
/// cell (0, 0): translating the anchor by whole cells translates the raster exactly, so a move
/// costs no rasterisation (reference notes §6, "sprite cache").
template <typename Scalar>
struct Sprite {
  Scalar rotation_rad;
  Scalar scale;
  Scalar cosine;  ///< of the rotation, as the raster used it
  Scalar sine;
  std::int16_t first_row;  ///< relative to the anchor's row
  std::uint16_t rows;
  std::uint32_t first_entry;   ///< into the row pool
  std::uint32_t first_span;    ///< into the span pool
  std::int32_t inner_cells;    ///< cells wiped, none clipped
  std::int16_t centre_column;  ///< the footprint's mean point, in cells from the anchor
  std::int16_t centre_row;
};

/// Every rotation × scale of one footprint, rasterised once for a grid's cell size: a convex
/// polygon (the stroke's hull, the paper's model; build()) or the area a tool's disc sweeps
/// along the stroke's path (build_swept(): not convex in general, a row may hold several
/// spans). Capacities: MaxSprites sprites, MaxPoolRows rows and MaxPoolSpans wiped spans over
/// all of them, MaxSpriteRows rows and MaxSpriteSpans spans in one.
template <typename Scalar, std::size_t MaxVertices, std::size_t MaxSprites, std::size_t MaxPoolRows,
          std::size_t MaxSpriteRows, std::size_t MaxPoolSpans = MaxPoolRows,
          std::size_t MaxSpriteSpans = MaxSpriteRows>
class FootprintSprites {
 public:
  using Point = Point2<Scalar>;
  static constexpr std::size_t max_vertices = MaxVertices;
  static constexpr std::size_t max_sprite_spans = MaxSpriteSpans;
  /// One wiped span a row, kept in the row itself: convex footprints only (build_swept()
  /// refuses with over_capacity), no span pool.
  static constexpr bool one_span_per_row =
      MaxPoolSpans <= MaxPoolRows && MaxSpriteSpans <= MaxSpriteRows;
  static_assert(MaxSpriteSpans <= 0x7FFF, "span indices are 16-bit");
  /// A sprite placed on the grid (place()): a convex raster with one span a row.
  template <std::size_t Rows>
  using Placed = std::conditional_t<one_span_per_row, ConvexFootprintRaster<Rows>,
                                    FootprintRaster<Rows, MaxSpriteSpans>>;

  /// `hull`: counter-clockwise convex footprint in metres relative to the copy's anchor.
  /// Errors in the arguments change nothing: empty_input (< 3 vertices), over_capacity
  /// (vertices, rotations × scales), non_finite_input, out_of_range (counts < 1, scales <= 0
  /// or min > max, cell <= 0). over_capacity found while rasterising (a sprite of more than
  /// MaxSpriteRows rows, a full row pool) leaves no sprites.
  Status build(std::span<const Point> hull, Scalar cell_m, const SpriteOptions<Scalar>& options) {
    WIPER_TRY(validate(hull, cell_m, options));
    return build_each(hull, cell_m, options, {}, Scalar(0));
  }

  /// The area a disc of `radius_m` sweeps along the closed stroke path `path` (metres relative
  /// to the copy's anchor; path.back() joins path.front()), scaled and turned with the copy
  /// while the tool's radius stays (rasterize_swept). `outline`: a convex polygon holding the
  /// path (its convex hull), for the exact keep-out test: placed_hull() gives it, scaled and
  /// turned, and the area lies within outline_margin() (the radius) of it.
  /// Errors as build(), and empty_input for no path point, non_finite_input for NaN/Inf in it,
  /// out_of_range for radius <= 0, over_capacity beyond MaxSpriteSpans spans in one sprite or
  /// MaxPoolSpans in all.
  Status build_swept(std::span<const Point> path, Scalar radius_m, std::span<const Point> outline,
                     Scalar cell_m, const SpriteOptions<Scalar>& options) {
    WIPER_TRY(validate(outline, cell_m, options));
    if (path.empty()) {
      return Status::empty_input;
    }
    if (!is_finite(radius_m)) {
      return Status::non_finite_input;
    }
    for (const Point& p : path) {
      if (!is_finite(p.x()) || !is_finite(p.y())) {
        return Status::non_finite_input;
      }
    }
    if (!(radius_m > Scalar(0))) {
      return Status::out_of_range;
    }
    return build_each(outline, cell_m, options, path, radius_m);
  }

  std::size_t size() const { return sprites_.size(); }
  /// Whether the sprites are build_swept()'s.
  bool swept() const { return !path_.empty(); }
  /// How far the footprint reaches beyond placed_hull(): build_swept()'s radius, else 0.
  Scalar outline_margin() const { return margin_; }
  int rotations() const { return rotations_; }
  int scales() const { return scales_; }
  Scalar cell_m() const { return cell_m_; }
  std::uint16_t id(int rotation, int scale) const {
    return static_cast<std::uint16_t>(rotation * scales_ + scale);
  }
  int rotation_of(std::uint16_t id) const { return id / scales_; }
  int scale_of(std::uint16_t id) const { return id % scales_; }
  const Sprite<Scalar>& sprite(std::uint16_t id) const { return sprites_[id]; }
  /// A sprite row's span moved to anchor column `column` and clipped to [0, columns).
  static CellSpan shift_clip(CellSpan span, int column, int columns) {
    int first = span.first + column;
    int end = span.end + column;
    first = first < 0 ? 0 : (first > columns ? columns : first);
    end = end > columns ? columns : (end < first ? first : end);
    return {static_cast<std::int16_t>(first), static_cast<std::int16_t>(end)};
  }

  /// Row k (0 … rows − 1) of sprite `id`, columns relative to the anchor.
  const SpriteRow& row(std::uint16_t id, std::uint16_t k) const {
    return pool_[sprites_[id].first_entry + k];
  }
  /// The wiped spans of row k of sprite `id` (columns relative to the anchor, increasing,
  /// disjoint; a convex footprint has one per row, perhaps empty).
  std::span<const CellSpan> spans(std::uint16_t id, std::uint16_t k) const {
    const SpriteRow& r = row(id, k);
    if constexpr (one_span_per_row) {
      return {&r.wiped, 1};
    } else {
      return {spans_.data() + sprites_[id].first_span + static_cast<std::size_t>(r.wiped.first),
              static_cast<std::size_t>(r.wiped.end)};
    }
  }

  /// The farthest any sprite reaches from its anchor, in cells (rows or columns): a copy
  /// anchored this far off the grid can still touch it.
  int reach_cells() const { return reach_; }
  std::int32_t largest_inner_cells() const {
    std::int32_t largest = 0;
    for (const auto& s : sprites_) {
      largest = s.inner_cells > largest ? s.inner_cells : largest;
    }
    return largest;
  }

  /// The footprint's convex outline for sprite `id` with its anchor at `anchor` (world metres):
  /// the hull behind the raster (for build_swept(), the outline given), for the exact keep-out
  /// test. over_capacity beyond N vertices.
  template <std::size_t N>
  Status placed_hull(std::uint16_t id, const Point& anchor, StaticVector<Point, N>& out) const {
    return placed(id, anchor, hull_.span(), out);
  }

  /// build_swept()'s path for sprite `id` with its anchor at `anchor` (world metres), scaled
  /// and turned: where the tool's centre runs. over_capacity beyond N points; empty for build().
  template <std::size_t N>
  Status placed_path(std::uint16_t id, const Point& anchor, StaticVector<Point, N>& out) const {
    return placed(id, anchor, path_.span(), out);
  }

  /// Sprite `id` with its anchor at cell (column, row) of `grid`, clipped to the grid, as the
  /// coverage map takes it; `off_grid_inner` gets the wiped cells the clipping cut off (they
  /// lie outside the region: spill). over_capacity beyond Rows rows.
  template <typename Raster>
  Status place(std::uint16_t id, int column, int row, const GridGeometry<Scalar>& grid, Raster& out,
               std::int32_t& off_grid_inner) const {
    if constexpr (one_span_per_row) {
      return place_convex(id, column, row, grid, out, off_grid_inner);
    } else {
      const Sprite<Scalar>& s = sprites_[id];
      out.clear(0);
      std::int32_t on_grid = 0;
      StaticVector<CellSpan, MaxSpriteSpans> row_spans;
      const Status walked =
          each_row_on_grid(s, row, grid, out.clipped, out.first_row, [&](std::uint16_t k) {
            const SpriteRow& entry = pool_[s.first_entry + k];
            out.clipped = out.clipped || reaches_off(entry.outer, column, grid.columns);
            row_spans.clear();
            for (const CellSpan& span : spans(id, k)) {
              out.clipped = out.clipped || reaches_off(span, column, grid.columns);
              const CellSpan placed = shift_clip(span, column, grid.columns);
              on_grid += placed.end - placed.first;
              if (placed.end > placed.first) {
                (void)row_spans.push_back(placed);
              }
            }
            return out.add_row(shift_clip(entry.outer, column, grid.columns), row_spans.span());
          });
      if (walked != Status::ok) {
        return walked;
      }
      off_grid_inner = s.inner_cells - on_grid;
      return Status::ok;
    }
  }

 private:
  // `points` (relative to the anchor) as sprite `id` places them with its anchor at `anchor`.
  template <std::size_t N>
  Status placed(std::uint16_t id, const Point& anchor, std::span<const Point> points,
                StaticVector<Point, N>& out) const {
    const Sprite<Scalar>& s = sprites_[id];
    out.clear();
    for (const Point& p : points) {
      WIPER_TRY(out.push_back(anchor + rotate_scale(p, s.cosine, s.sine, s.scale)));
    }
    return Status::ok;
  }

  static Point rotate_scale(const Point& p, Scalar cosine, Scalar sine, Scalar scale) {
    return Point(scale * (cosine * p.x() - sine * p.y()), scale * (sine * p.x() + cosine * p.y()));
  }

  // `points` turned and scaled for one sprite, with their box and mean.
  struct Turned {
    StaticVector<Point, MaxVertices> points;
    Scalar min_x = Scalar(0);
    Scalar max_x = Scalar(0);
    Scalar min_y = Scalar(0);
    Scalar max_y = Scalar(0);
    Point mean = Point::Zero();
  };
  static Status turn(std::span<const Point> points, Scalar cosine, Scalar sine, Scalar scale,
                     Turned& out) {
    out.points.clear();
    Point sum(Scalar(0), Scalar(0));
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Point q = rotate_scale(points[i], cosine, sine, scale);
      WIPER_TRY(out.points.push_back(q));
      out.min_x = i == 0 ? q.x() : std::min(out.min_x, q.x());
      out.max_x = i == 0 ? q.x() : std::max(out.max_x, q.x());
      out.min_y = i == 0 ? q.y() : std::min(out.min_y, q.y());
      out.max_y = i == 0 ? q.y() : std::max(out.max_y, q.y());
      sum += q;
    }
    out.mean = sum / static_cast<Scalar>(points.size());
    return Status::ok;
  }

  // place() for one span a row: straight into the convex raster's two span lists.
  template <typename Raster>
  Status place_convex(std::uint16_t id, int column, int row, const GridGeometry<Scalar>& grid,
                      Raster& out, std::int32_t& off_grid_inner) const {
    const Sprite<Scalar>& s = sprites_[id];
    out.inner.clear();
    out.outer.clear();
    out.clipped = false;
    out.first_row = 0;
    std::int32_t on_grid = 0;
    // (A plain loop, not each_row_on_grid(): the hull's hot path, 1 % of a plan on the M7.)
    bool started = false;
    for (std::uint16_t k = 0; k < s.rows; ++k) {
      const int r = row + s.first_row + k;
      if (r < 0 || r >= grid.rows) {
        out.clipped = true;
        continue;
      }
      if (!started) {
        out.first_row = r;
        started = true;
      }
      const SpriteRow& entry = pool_[s.first_entry + k];
      out.clipped = out.clipped || reaches_off(entry.wiped, column, grid.columns) ||
                    reaches_off(entry.outer, column, grid.columns);
      const CellSpan inner = shift_clip(entry.wiped, column, grid.columns);
      on_grid += inner.end - inner.first;
      WIPER_TRY(out.inner.push_back(inner));
      WIPER_TRY(out.outer.push_back(shift_clip(entry.outer, column, grid.columns)));
    }
    off_grid_inner = s.inner_cells - on_grid;
    return Status::ok;
  }

  // Calls each(k) for the rows k of sprite `s` anchored at `row` that lie on the grid, in
  // order; `first_row` gets the first of them, `clipped` is set if any lies off it.
  template <typename Each>
  static Status each_row_on_grid(const Sprite<Scalar>& s, int row, const GridGeometry<Scalar>& grid,
                                 bool& clipped, int& first_row, Each&& each) {
    bool started = false;
    for (std::uint16_t k = 0; k < s.rows; ++k) {
      const int r = row + s.first_row + k;
      if (r < 0 || r >= grid.rows) {
        clipped = true;
        continue;
      }
      if (!started) {
        first_row = r;
        started = true;
      }
      WIPER_TRY(each(k));
    }
    return Status::ok;
  }

  static bool reaches_off(CellSpan span, int column, int columns) {
    return span.end > span.first && (span.first + column < 0 || span.end + column > columns);
  }

  static Status validate(std::span<const Point> hull, Scalar cell_m,
                         const SpriteOptions<Scalar>& options) {
    if (hull.size() < 3) {
      return Status::empty_input;
    }
    if (hull.size() > MaxVertices) {
      return Status::over_capacity;
    }
    for (const Point& p : hull) {
      if (!is_finite(p.x()) || !is_finite(p.y())) {
        return Status::non_finite_input;
      }
    }
    if (!is_finite(cell_m) || !is_finite(options.min_scale) || !is_finite(options.max_scale)) {
      return Status::non_finite_input;
    }
    if (options.rotations < 1 || options.scales < 1 || !(cell_m > Scalar(0)) ||
        !(options.min_scale > Scalar(0)) || options.max_scale < options.min_scale) {
      return Status::out_of_range;
    }
    if (static_cast<std::size_t>(options.rotations) * static_cast<std::size_t>(options.scales) >
        MaxSprites) {
      return Status::over_capacity;
    }
    return Status::ok;
  }

  // Every rotation × scale: of the convex `hull`, or (a non-empty `path`) of the disc of
  // `radius` swept along it.
  Status build_each(std::span<const Point> hull, Scalar cell_m,
                    const SpriteOptions<Scalar>& options, std::span<const Point> path,
                    Scalar radius) {
    sprites_.clear();
    pool_.clear();
    spans_.clear();
    hull_.clear();
    path_.clear();
    reach_ = 0;
    for (const Point& p : hull) {
      WIPER_TRY(hull_.push_back(p));
    }
    for (const Point& p : path) {
      WIPER_TRY(path_.push_back(p));
    }
    const bool swept = !path.empty();
    margin_ = swept ? radius : Scalar(0);
    rotations_ = options.rotations;
    scales_ = options.scales;
    cell_m_ = cell_m;
    cover_ = options.cover;
    for (int k = 0; k < options.rotations; ++k) {
      double sine = 0.0;
      double cosine = 0.0;
      const double angle = 6.283185307179586 * static_cast<double>(k) / options.rotations;
      sin_cos(angle, sine, cosine);
      for (int l = 0; l < options.scales; ++l) {
        const Scalar scale = options.scales == 1
                                 ? options.min_scale
                                 : options.min_scale + (options.max_scale - options.min_scale) *
                                                           static_cast<Scalar>(l) /
                                                           static_cast<Scalar>(options.scales - 1);
        Status status = Status::over_capacity;  // a swept footprint in one span a row
        if (!swept) {
          status = add_sprite(hull, static_cast<Scalar>(angle), static_cast<Scalar>(cosine),
                              static_cast<Scalar>(sine), scale);
        } else if constexpr (!one_span_per_row) {
          status = add_swept_sprite(path, radius, static_cast<Scalar>(angle),
                                    static_cast<Scalar>(cosine), static_cast<Scalar>(sine), scale);
        }
        if (status != Status::ok) {
          sprites_.clear();
          pool_.clear();
          spans_.clear();
          return status;
        }
      }
    }
    return Status::ok;
  }

  // A local grid whose cell (c_lo, r_lo) … holds [min, max] with a free cell on every side;
  // the anchor is the centre of cell (0, 0).
  struct LocalGrid {
    GridGeometry<Scalar> grid;
    int c_lo;
    int r_lo;
  };
  Status local_grid(Scalar min_x, Scalar max_x, Scalar min_y, Scalar max_y, LocalGrid& out) const {
    const Scalar half = cell_m_ / Scalar(2);
    const int c_lo = static_cast<int>(std::floor((min_x + half) / cell_m_)) - 1;
    const int c_hi = static_cast<int>(std::floor((max_x + half) / cell_m_)) + 1;
    const int r_lo = static_cast<int>(std::floor((min_y + half) / cell_m_)) - 1;
    const int r_hi = static_cast<int>(std::floor((max_y + half) / cell_m_)) + 1;
    if (c_hi - c_lo + 1 > 32000 || r_hi - r_lo + 1 > static_cast<int>(MaxSpriteRows) + 2) {
      return Status::over_capacity;
    }
    out = {GridGeometry<Scalar>{-half + cell_m_ * static_cast<Scalar>(c_lo),
                                -half + cell_m_ * static_cast<Scalar>(r_lo), cell_m_,
                                c_hi - c_lo + 1, r_hi - r_lo + 1},
           c_lo, r_lo};
    return Status::ok;
  }

  Status add_sprite(std::span<const Point> hull, Scalar angle, Scalar cosine, Scalar sine,
                    Scalar scale) {
    Turned turned;
    WIPER_TRY(turn(hull, cosine, sine, scale, turned));
    LocalGrid local{};
    WIPER_TRY(local_grid(turned.min_x, turned.max_x, turned.min_y, turned.max_y, local));
    WIPER_TRY(
        (rasterize_convex<Scalar, kLocalRows>(turned.points.span(), local.grid, raster_, cover_)));
    return keep(raster_, local, angle, cosine, sine, scale, turned.mean);
  }

  Status add_swept_sprite(std::span<const Point> path, Scalar radius, Scalar angle, Scalar cosine,
                          Scalar sine, Scalar scale) {
    Turned turned;
    WIPER_TRY(turn(path, cosine, sine, scale, turned));
    LocalGrid local{};
    WIPER_TRY(local_grid(turned.min_x - radius, turned.max_x + radius, turned.min_y - radius,
                         turned.max_y + radius, local));
    WIPER_TRY((rasterize_swept<Scalar, kLocalRows, kLocalSpans>(
        turned.points.span(), radius, local.grid, swept_raster_, cover_)));
    return keep(swept_raster_, local, angle, cosine, sine, scale, turned.mean);
  }

  // Keeps a rasterised sprite: its rows but the free ones at either end (no cell touched).
  template <typename Raster>
  Status keep(const Raster& raster, const LocalGrid& local, Scalar angle, Scalar cosine,
              Scalar sine, Scalar scale, const Point& centre) {
    std::size_t begin = 0;
    std::size_t end = raster.outer.size();
    while (begin < end && raster.outer[begin].end <= raster.outer[begin].first) {
      ++begin;
    }
    while (end > begin && raster.outer[end - 1].end <= raster.outer[end - 1].first) {
      --end;
    }
    std::size_t span_count = 0;
    for (std::size_t k = begin; k < end; ++k) {
      span_count += raster.spans(k).size();
    }
    if (end - begin > MaxSpriteRows || pool_.size() + (end - begin) > MaxPoolRows ||
        span_count > MaxSpriteSpans ||
        (!one_span_per_row && spans_.size() + span_count > MaxPoolSpans)) {
      return Status::over_capacity;
    }
    Sprite<Scalar> sprite{};
    sprite.rotation_rad = angle;
    sprite.scale = scale;
    sprite.cosine = cosine;
    sprite.sine = sine;
    sprite.first_row =
        static_cast<std::int16_t>(raster.first_row + static_cast<int>(begin) + local.r_lo);
    sprite.rows = static_cast<std::uint16_t>(end - begin);
    sprite.first_entry = static_cast<std::uint32_t>(pool_.size());
    sprite.first_span = static_cast<std::uint32_t>(spans_.size());
    sprite.centre_column =
        static_cast<std::int16_t>(std::floor(centre.x() / cell_m_ + Scalar(0.5)));
    sprite.centre_row = static_cast<std::int16_t>(std::floor(centre.y() / cell_m_ + Scalar(0.5)));
    const int c_lo = local.c_lo;
    auto shift = [c_lo](CellSpan span) {
      return CellSpan{static_cast<std::int16_t>(span.first + c_lo),
                      static_cast<std::int16_t>(span.end + c_lo)};
    };
    for (std::size_t k = begin; k < end; ++k) {
      const std::span<const CellSpan> wiped = raster.spans(k);
      SpriteRow entry{shift(raster.outer[k]), CellSpan{0, 0}};
      for (const CellSpan& span : wiped) {
        sprite.inner_cells += span.end - span.first;
      }
      if constexpr (one_span_per_row) {
        entry.wiped = shift(wiped[0]);  // a convex raster's row: its one span
      } else {
        entry.wiped = {static_cast<std::int16_t>(spans_.size() - sprite.first_span),
                       static_cast<std::int16_t>(wiped.size())};
        for (const CellSpan& span : wiped) {
          WIPER_TRY(spans_.push_back(shift(span)));
        }
      }
      const int row = sprite.first_row + static_cast<int>(k - begin);
      reach_ = std::max({reach_, row < 0 ? -row : row, std::abs(raster.outer[k].first + c_lo),
                         std::abs(raster.outer[k].end + c_lo)});
      WIPER_TRY(pool_.push_back(entry));
    }
    return sprites_.push_back(sprite);
  }

  StaticVector<Point, MaxVertices> hull_;
  StaticVector<Point, one_span_per_row ? 1 : MaxVertices> path_;  // build_swept()'s
  StaticVector<Sprite<Scalar>, MaxSprites> sprites_;
  StaticVector<SpriteRow, MaxPoolRows> pool_;
  StaticVector<CellSpan, one_span_per_row ? 1 : MaxPoolSpans> spans_;
  // A sprite's local raster: a free row at either end.
  static constexpr std::size_t kLocalRows = MaxSpriteRows + 2;
  static constexpr std::size_t kLocalSpans = one_span_per_row ? 1 : MaxSpriteSpans;
  ConvexFootprintRaster<kLocalRows> raster_;
  FootprintRaster<kLocalRows, kLocalSpans> swept_raster_;
  int rotations_ = 0;
  int scales_ = 0;
  int reach_ = 0;
  Scalar cell_m_ = Scalar(0);
  CellCover cover_ = CellCover::centre;
  Scalar margin_ = Scalar(0);
};

}  // namespace wiper
