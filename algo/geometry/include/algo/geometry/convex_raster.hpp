#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <type_traits>

#include "algo/core/static_vector.hpp"
#include "algo/geometry/grid.hpp"

namespace wiper {

/// Columns [first, end) of one raster row.
struct CellSpan {
  std::int16_t first;
  std::int16_t end;
};

/// Which cells a footprint counts as wiped.
enum class CellCover : std::uint8_t {
  /// Cells it covers whole: conservative, but a copy then loses a rim of about half a cell
  /// all round, which lands as overlap where copies meet and as spill along the table's edge.
  whole,
  /// Cells whose centre it contains: a sample of its area at the cell centres, so the cells it
  /// counts match its area with no rim lost (and, over a region classified the same way, the
  /// table's area).
  centre,
};

/// A convex footprint on a grid, as two sets of row spans from `first_row` up: `inner` — the
/// cells it wipes (CellCover: covered whole, or by their centre), and `outer` — cells it
/// touches at all (these must avoid keep-outs). Both are clipped to the grid; `clipped` says
/// the footprint reaches past it.
template <std::size_t MaxRows>
struct ConvexFootprintRaster {
  int first_row = 0;
  StaticVector<CellSpan, MaxRows> inner;
  StaticVector<CellSpan, MaxRows> outer;
  bool clipped = false;

  static constexpr bool one_span_per_row = true;
  /// As FootprintRaster: row k's wiped spans (one, perhaps empty).
  std::size_t rows() const { return inner.size(); }
  std::span<const CellSpan> spans(std::size_t k) const { return {inner.data() + k, 1}; }
};

/// Scanline rasterisation of a convex polygon, exact rather than Bresenham-stepped: per row
/// band [y₀, y₁] the polygon's boundary is intersected at y₀ and y₁. Because the left boundary
/// x_L(y) of a convex polygon is convex and the right x_R(y) concave, a cell of the band is
/// covered whole iff x₀ >= max(x_L(y₀), x_L(y₁)) and x₁ <= min(x_R(y₀), x_R(y₁)); the band's
/// touched extent adds the vertices inside the band. No erosion margin is needed. By centre,
/// a cell is inner iff its centre lies in [x_L, x_R] on the band's middle line.
///
/// `hull` is counter-clockwise and convex (ConvexHull's output). over_capacity if the
/// footprint spans more than MaxRows rows of the grid; empty_input for fewer than 3 vertices.
template <typename Scalar, std::size_t MaxRows>
Status rasterize_convex(std::type_identity_t<std::span<const Point2<Scalar>>> hull,
                        const GridGeometry<Scalar>& grid, ConvexFootprintRaster<MaxRows>& out,
                        CellCover cover = CellCover::whole) {
  if (hull.size() < 3) {
    return Status::empty_input;
  }
  Scalar min_y = hull[0].y(), max_y = hull[0].y(), min_x = hull[0].x(), max_x = hull[0].x();
  for (const auto& p : hull) {
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
  }
  const Scalar s = grid.cell_m;
  // Rows whose closed band meets [min_y, max_y].
  const int row_low = static_cast<int>(std::floor((min_y - grid.origin_y) / s));
  const int row_high = static_cast<int>(std::floor((max_y - grid.origin_y) / s));
  const int first = std::max(row_low, 0);
  const int last = std::min(row_high, grid.rows - 1);
  out.inner.clear();
  out.outer.clear();
  out.first_row = first;
  out.clipped = row_low < 0 || row_high > grid.rows - 1 ||
                std::floor((min_x - grid.origin_x) / s) < Scalar(0) ||
                std::floor((max_x - grid.origin_x) / s) > static_cast<Scalar>(grid.columns - 1);
  if (last < first) {
    return Status::ok;  // entirely off the grid
  }
  if (static_cast<std::size_t>(last - first) + 1 > MaxRows) {
    return Status::over_capacity;
  }
  // x-extent of the polygon on the horizontal line y (clamped into its y-range).
  auto extent_at = [&](Scalar y, Scalar& left, Scalar& right) {
    left = max_x;
    right = min_x;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const auto& a = hull[i];
      const auto& b = hull[(i + 1) % hull.size()];
      const Scalar lo = std::min(a.y(), b.y());
      const Scalar hi = std::max(a.y(), b.y());
      if (y < lo || y > hi) {
        continue;
      }
      const Scalar x = hi > lo ? a.x() + (b.x() - a.x()) * (y - a.y()) / (b.y() - a.y())
                               : std::min(a.x(), b.x());
      const Scalar x_other = hi > lo ? x : std::max(a.x(), b.x());
      left = std::min(left, std::min(x, x_other));
      right = std::max(right, std::max(x, x_other));
    }
  };
  auto to_column = [&](Scalar x) { return (x - grid.origin_x) / s; };
  auto clamp_column = [&](Scalar c) {
    return static_cast<std::int16_t>(std::clamp(c, Scalar(0), static_cast<Scalar>(grid.columns)));
  };
  for (int row = first; row <= last; ++row) {
    const Scalar y0 = grid.origin_y + s * static_cast<Scalar>(row);
    const Scalar y1 = y0 + s;
    // Covered whole: the band lies within the polygon's y-range and both boundary lines hold.
    CellSpan inner{0, 0};
    const Scalar middle = y0 + s / Scalar(2);
    if (cover == CellCover::centre) {
      if (middle >= min_y && middle <= max_y) {
        Scalar l, r;
        extent_at(middle, l, r);
        inner = {clamp_column(std::ceil(to_column(l) - Scalar(0.5))),
                 clamp_column(std::floor(to_column(r) - Scalar(0.5)) + Scalar(1))};
      }
    } else if (y0 >= min_y && y1 <= max_y) {
      Scalar l0, r0, l1, r1;
      extent_at(y0, l0, r0);
      extent_at(y1, l1, r1);
      const Scalar lo = to_column(std::max(l0, l1));
      const Scalar hi = to_column(std::min(r0, r1));
      inner = {clamp_column(std::ceil(lo)), clamp_column(std::floor(hi))};
    }
    if (inner.end < inner.first) {
      inner.end = inner.first;
    }
    // Touched: the extent at the band's ends (clamped into the polygon) and its vertices in it.
    Scalar left, right, l, r;
    extent_at(std::clamp(y0, min_y, max_y), left, right);
    extent_at(std::clamp(y1, min_y, max_y), l, r);
    left = std::min(left, l);
    right = std::max(right, r);
    for (const auto& p : hull) {
      if (p.y() >= y0 && p.y() <= y1) {
        left = std::min(left, p.x());
        right = std::max(right, p.x());
      }
    }
    CellSpan outer{clamp_column(std::floor(to_column(left))),
                   clamp_column(std::floor(to_column(right)) + Scalar(1))};
    WIPER_TRY(out.inner.push_back(inner));
    WIPER_TRY(out.outer.push_back(outer));
  }
  return Status::ok;
}

}  // namespace wiper
