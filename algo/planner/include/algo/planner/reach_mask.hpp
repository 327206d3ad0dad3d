#pragma once

#include <array>
#include <cstddef>

#include "algo/core/point2.hpp"
#include "algo/core/result.hpp"

namespace wiper {

/// What blocking the cells beyond an arm's reach found.
template <typename Scalar>
struct ReachMaskReport {
  std::size_t blocked = 0;        ///< inside cells blocked (were to be wiped)
  std::size_t inside_before = 0;  ///< inside cells before
  Point2<Scalar> unreachable_at = Point2<Scalar>::Zero();  ///< a corner the arm could not reach
  bool any_unreachable = false;
  /// The share of the region's inside cells beyond reach.
  double unreachable() const {
    return inside_before > 0 ? static_cast<double>(blocked) / static_cast<double>(inside_before)
                             : 0.0;
  }
};

/// Blocks the region's cells the arm cannot reach (Region::block: no copy may touch them), the
/// same way on the board and on the host: `reachable(point)` (a table point; ok, unreachable,
/// or non_finite_input, which ends the mask) is asked at the corners of every `stride` × `stride`
/// block of cells, row of corners by row, and a block with an unreachable corner is blocked
/// whole. Stride 1 asks at every cell's corners (the board); a finer host raster asks at the
/// corners of the board-sized blocks, so both ask the reach check the same question at about
/// the same points. MaxCorners bounds the corners along a row (columns / stride + 2).
/// Errors: out_of_range (stride < 1, or a row of corners beyond MaxCorners), non_finite_input.
template <std::size_t MaxCorners, typename Region, typename Reachable>
Status block_unreachable_cells(Region& region, Reachable&& reachable, int stride,
                               ReachMaskReport<typename Region::Point::Scalar>& report) {
  using Scalar = typename Region::Point::Scalar;
  const auto& grid = region.grid();
  if (stride < 1) {
    return Status::out_of_range;
  }
  const int blocks_across = (grid.columns + stride - 1) / stride;
  const int blocks_up = (grid.rows + stride - 1) / stride;
  if (static_cast<std::size_t>(blocks_across) + 1 > MaxCorners) {
    return Status::out_of_range;
  }
  report = ReachMaskReport<Scalar>{};
  report.inside_before = region.inside_cells();
  std::array<bool, MaxCorners> below{};
  std::array<bool, MaxCorners> here{};
  for (int up = 0; up <= blocks_up; ++up) {
    for (int across = 0; across <= blocks_across; ++across) {
      const int column = across * stride < grid.columns ? across * stride : grid.columns;
      const int row = up * stride < grid.rows ? up * stride : grid.rows;
      const Point2<Scalar> corner(grid.origin_x + static_cast<Scalar>(column) * grid.cell_m,
                                  grid.origin_y + static_cast<Scalar>(row) * grid.cell_m);
      const Status status = reachable(corner);
      if (status == Status::non_finite_input) {
        return status;
      }
      here[static_cast<std::size_t>(across)] = status == Status::ok;
      if (status != Status::ok) {
        report.unreachable_at = corner;
        report.any_unreachable = true;
      }
    }
    for (int across = 0; up > 0 && across < blocks_across; ++across) {
      const auto a = static_cast<std::size_t>(across);
      if (below[a] && below[a + 1] && here[a] && here[a + 1]) {
        continue;
      }
      for (int r = (up - 1) * stride; r < up * stride && r < grid.rows; ++r) {
        for (int c = across * stride; c < (across + 1) * stride && c < grid.columns; ++c) {
          WIPER_TRY(region.block(c, r));
        }
      }
    }
    below = here;
  }
  report.blocked = report.inside_before - region.inside_cells();
  return Status::ok;
}

}  // namespace wiper
