#pragma once

#include <cmath>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/geometry/polygon.hpp"

namespace wiper {

/// How finely to raster a table for a footprint. The raster decides what the plan is worth on
/// the real surface: a copy counts only the cells it covers whole, so a footprint only a few
/// cells across loses a cell-wide rim to the model (copies then overlap for nothing), and the
/// uncovered band beside a keep-out is about half a cell. Fixed cells along the table (the
/// paper's 100) make both depend on the table's size; this fixes them to the footprint's.
struct RasterRequest {
  /// The footprint's narrowest width at the smallest scale, in cells.
  int cells_across_footprint = 16;
  /// Tables with keep-outs: finer still (the band beside a keep-out is about half a cell).
  int cells_across_footprint_near_keep_outs = 24;
  std::size_t max_cells = 0;        ///< the planner's raster capacity
  std::size_t max_sprite_rows = 0;  ///< rows one copy may span (at its diameter, largest scale)
};

/// The extent of a convex footprint (counter-clockwise): its narrowest width (over its edges,
/// the farthest vertex from the edge's line: the width of a convex polygon is attained at an
/// edge) and its diameter (the farthest two vertices).
template <typename Scalar>
struct FootprintExtent {
  Scalar narrowest_m = Scalar(0);
  Scalar diameter_m = Scalar(0);
};

template <typename Scalar>
Result<FootprintExtent<Scalar>> extent_of(std::span<const Point2<Scalar>> hull) {
  if (hull.size() < 3) {
    return Status::too_few_vertices;
  }
  FootprintExtent<Scalar> extent;
  bool first = true;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Point2<Scalar>& a = hull[i];
    const Point2<Scalar>& b = hull[(i + 1) % hull.size()];
    if (!is_finite(a.x()) || !is_finite(a.y())) {
      return Status::non_finite_input;
    }
    const Point2<Scalar> edge = b - a;
    const Scalar length = edge.norm();
    Scalar farthest = Scalar(0);
    for (const Point2<Scalar>& p : hull) {
      extent.diameter_m = std::fmax(extent.diameter_m, (p - a).norm());
      if (length > Scalar(0)) {
        const Point2<Scalar> d = p - a;
        farthest = std::fmax(farthest, std::fabs(edge.x() * d.y() - edge.y() * d.x()) / length);
      }
    }
    if (length > Scalar(0) && (first || farthest < extent.narrowest_m)) {
      extent.narrowest_m = farthest;
      first = false;
    }
  }
  if (!(extent.narrowest_m > Scalar(0))) {
    return Status::zero_area;
  }
  return extent;
}

/// Cells along the longer side of a `width_m` × `height_m` grid (the outline's box and its
/// margin) such that the footprint is `cells_across_footprint` cells across, as near as the
/// capacities allow (then coarser). Errors: non_finite_input, out_of_range (a scale or
/// capacity that no raster fits).
template <typename Scalar>
Result<int> cells_along_longer_side_for(Scalar width_m, Scalar height_m,
                                        const FootprintExtent<Scalar>& footprint, Scalar min_scale,
                                        Scalar max_scale, bool has_keep_outs,
                                        const RasterRequest& request) {
  if (!is_finite(width_m) || !is_finite(height_m) || !is_finite(min_scale) ||
      !is_finite(max_scale) || !is_finite(footprint.narrowest_m) ||
      !is_finite(footprint.diameter_m)) {
    return Status::non_finite_input;
  }
  if (!(width_m > Scalar(0)) || !(height_m > Scalar(0)) || !(min_scale > Scalar(0)) ||
      max_scale < min_scale || !(footprint.narrowest_m > Scalar(0)) ||
      request.cells_across_footprint < 1 || request.cells_across_footprint_near_keep_outs < 1 ||
      request.max_cells < 4 || request.max_sprite_rows < 3) {
    return Status::out_of_range;
  }
  const double longer = static_cast<double>(std::fmax(width_m, height_m));
  const double shorter = static_cast<double>(std::fmin(width_m, height_m));
  const int across = has_keep_outs ? request.cells_across_footprint_near_keep_outs
                                   : request.cells_across_footprint;
  const double wanted_cell =
      static_cast<double>(footprint.narrowest_m * min_scale) / static_cast<double>(across);
  // A copy at the largest scale spans at most max_sprite_rows − 2 rows in any rotation.
  const double smallest_cell = static_cast<double>(footprint.diameter_m * max_scale) /
                               static_cast<double>(request.max_sprite_rows - 2);
  auto fits = [&](int n) {
    const double cell = longer / static_cast<double>(n);
    const double rows = std::ceil(shorter / cell - 1e-9);
    return cell >= smallest_cell &&
           static_cast<double>(n) * rows <= static_cast<double>(request.max_cells);
  };
  int n = static_cast<int>(std::ceil(longer / wanted_cell - 1e-9));
  n = n < 1 ? 1 : (n > 4096 ? 4096 : n);
  while (n > 1 && !fits(n)) {
    --n;
  }
  if (!fits(n)) {
    return Status::out_of_range;
  }
  // The shorter side in whole cells as nearly as a raster up to an eighth finer allows: a table
  // edge along the box then runs on a cell border, not through a row that its centre assigns
  // to the table or not wholesale (a systematic error in coverage and spill along that edge).
  auto slack = [&](int k) {
    const double rows = shorter / (longer / static_cast<double>(k));
    return std::ceil(rows - 1e-9) - rows;
  };
  int best = n;
  for (int k = n + 1; k <= n + n / 8 && k <= 4096 && fits(k); ++k) {
    if (slack(k) < slack(best) - 1e-6) {
      best = k;
    }
  }
  return best;
}

}  // namespace wiper
