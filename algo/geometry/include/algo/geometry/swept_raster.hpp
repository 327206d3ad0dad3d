#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <type_traits>

#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/geometry/footprint_raster.hpp"
#include "algo/geometry/grid.hpp"

namespace wiper {

/// Squared distance from p to the segment [a, b].
template <typename Scalar>
Scalar squared_segment_distance(const Point2<Scalar>& p, const Point2<Scalar>& a,
                                const Point2<Scalar>& b) {
  const Point2<Scalar> ab = b - a;
  const Scalar length = ab.squaredNorm();
  Scalar t = length > Scalar(0) ? (p - a).dot(ab) / length : Scalar(0);
  t = t < Scalar(0) ? Scalar(0) : (t > Scalar(1) ? Scalar(1) : t);
  return (a + t * ab - p).squaredNorm();
}

/// The area a disc of `radius` sweeps along the closed polyline `path` (the tool's contact
/// along one period of a stroke: path[K−1] joins path[0]), on `grid`. Not convex in general (a
/// looping stroke leaves its loop's middle unwiped), so a row may hold several wiped spans.
/// A cell is wiped by centre when its centre lies within `radius` of the path; covered whole,
/// conservatively, when it lies within radius − h (h: half the cell's diagonal, so every
/// point of the cell is within radius); touched when within radius + h. Rows and spans are
/// clipped to the grid (`clipped` says the footprint reaches past it).
///
/// empty_input for no point; non_finite_input for NaN/Inf; out_of_range for radius <= 0;
/// over_capacity beyond MaxRows rows or MaxSpans spans.
template <typename Scalar, std::size_t MaxRows, std::size_t MaxSpans>
Status rasterize_swept(std::type_identity_t<std::span<const Point2<Scalar>>> path, Scalar radius,
                       const GridGeometry<Scalar>& grid, FootprintRaster<MaxRows, MaxSpans>& out,
                       CellCover cover = CellCover::whole) {
  if (path.empty()) {
    return Status::empty_input;
  }
  if (!is_finite(radius)) {
    return Status::non_finite_input;
  }
  Scalar min_x = path[0].x(), max_x = path[0].x(), min_y = path[0].y(), max_y = path[0].y();
  for (const auto& p : path) {
    if (!is_finite(p.x()) || !is_finite(p.y())) {
      return Status::non_finite_input;
    }
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y());
    max_y = std::max(max_y, p.y());
  }
  if (!(radius > Scalar(0))) {
    return Status::out_of_range;
  }
  const Scalar s = grid.cell_m;
  const Scalar half_diagonal = s * Scalar(0.7071067811865476);
  const Scalar touch = radius + half_diagonal;
  const Scalar wipe = cover == CellCover::centre ? radius : radius - half_diagonal;
  const Scalar touch_sq = touch * touch;
  const Scalar wipe_sq = wipe > Scalar(0) ? wipe * wipe : Scalar(-1);
  // Rows whose centre line can be touched: centres within `touch` of the path's box.
  const int row_low =
      static_cast<int>(std::ceil((min_y - touch - grid.origin_y) / s - Scalar(0.5)));
  const int row_high =
      static_cast<int>(std::floor((max_y + touch - grid.origin_y) / s - Scalar(0.5)));
  const int col_low =
      static_cast<int>(std::ceil((min_x - touch - grid.origin_x) / s - Scalar(0.5)));
  const int col_high =
      static_cast<int>(std::floor((max_x + touch - grid.origin_x) / s - Scalar(0.5)));
  const int first = std::max(row_low, 0);
  const int last = std::min(row_high, grid.rows - 1);
  const int c_first = std::max(col_low, 0);
  const int c_last = std::min(col_high, grid.columns - 1);
  out.clear(first);
  out.clipped =
      row_low < 0 || row_high > grid.rows - 1 || col_low < 0 || col_high > grid.columns - 1;
  if (last < first || c_last < c_first) {
    out.first_row = 0;
    return Status::ok;  // entirely off the grid
  }
  const std::size_t n = path.size();
  StaticVector<CellSpan, MaxSpans> wiped;
  for (int row = first; row <= last; ++row) {
    const Scalar y = grid.origin_y + s * (static_cast<Scalar>(row) + Scalar(0.5));
    wiped.clear();
    int touched_first = grid.columns;
    int touched_end = 0;
    int run_first = -1;
    for (int c = c_first; c <= c_last + 1; ++c) {
      bool is_wiped = false;
      if (c <= c_last) {
        const Point2<Scalar> centre(grid.origin_x + s * (static_cast<Scalar>(c) + Scalar(0.5)), y);
        Scalar best = touch_sq;
        bool touched = false;
        for (std::size_t i = 0; i < n && !(best <= wipe_sq); ++i) {
          const Scalar d = squared_segment_distance(centre, path[i], path[(i + 1) % n]);
          if (d <= touch_sq) {
            touched = true;
            best = d < best ? d : best;
          }
        }
        if (touched) {
          touched_first = std::min(touched_first, c);
          touched_end = std::max(touched_end, c + 1);
        }
        is_wiped = touched && best <= wipe_sq;
      }
      if (is_wiped && run_first < 0) {
        run_first = c;
      } else if (!is_wiped && run_first >= 0) {
        WIPER_TRY(wiped.push_back(
            CellSpan{static_cast<std::int16_t>(run_first), static_cast<std::int16_t>(c)}));
        run_first = -1;
      }
    }
    const CellSpan touched = touched_end > touched_first
                                 ? CellSpan{static_cast<std::int16_t>(touched_first),
                                            static_cast<std::int16_t>(touched_end)}
                                 : CellSpan{0, 0};
    WIPER_TRY(out.add_row(touched, wiped.span()));
  }
  return Status::ok;
}

}  // namespace wiper
