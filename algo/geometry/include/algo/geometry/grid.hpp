#pragma once

#include <cmath>
#include <cstddef>

#include "algo/core/result.hpp"
#include "algo/geometry/polygon.hpp"

namespace wiper {

/// Square cells over the plane: cell (column c, row r) is the closed box
/// [x₀ + c·s, x₀ + (c+1)·s] × [y₀ + r·s, y₀ + (r+1)·s], s = cell_m.
template <typename Scalar>
struct GridGeometry {
  Scalar origin_x;
  Scalar origin_y;
  Scalar cell_m;
  int columns;
  int rows;

  /// The grid with `cells_along_longer_side` cells along the longer side of `box` grown by
  /// `margin_m` on every side. out_of_range unless 1 <= cells <= 4096 and margin >= 0;
  /// zero_area for a box without extent; non_finite_input for NaN/Inf.
  static Result<GridGeometry> covering(const Box<Scalar>& box, int cells_along_longer_side,
                                       Scalar margin_m = Scalar(0)) {
    if (!is_finite(box.min_x) || !is_finite(box.min_y) || !is_finite(box.max_x) ||
        !is_finite(box.max_y) || !is_finite(margin_m)) {
      return Status::non_finite_input;
    }
    if (cells_along_longer_side < 1 || cells_along_longer_side > 4096 || margin_m < Scalar(0)) {
      return Status::out_of_range;
    }
    const Scalar width = box.max_x - box.min_x + Scalar(2) * margin_m;
    const Scalar height = box.max_y - box.min_y + Scalar(2) * margin_m;
    if (!(width > Scalar(0)) || !(height > Scalar(0))) {
      return Status::zero_area;
    }
    const Scalar cell = std::max(width, height) / static_cast<Scalar>(cells_along_longer_side);
    return GridGeometry{box.min_x - margin_m, box.min_y - margin_m, cell,
                        std::max(1, static_cast<int>(std::ceil(width / cell - Scalar(1e-9)))),
                        std::max(1, static_cast<int>(std::ceil(height / cell - Scalar(1e-9))))};
  }

  std::size_t cells() const {
    return static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
  }
  std::size_t index(int column, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns) +
           static_cast<std::size_t>(column);
  }
  Box<Scalar> cell_box(int column, int row) const {
    return {origin_x + cell_m * static_cast<Scalar>(column),
            origin_y + cell_m * static_cast<Scalar>(row),
            origin_x + cell_m * static_cast<Scalar>(column + 1),
            origin_y + cell_m * static_cast<Scalar>(row + 1)};
  }
};

}  // namespace wiper
