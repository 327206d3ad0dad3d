#pragma once

#include <Eigen/Core>

namespace wiper {

/// A point (or a vector) in a plane: the table plane's x, y in metres wherever the project
/// speaks of table geometry.
template <typename Scalar>
using Point2 = Eigen::Matrix<Scalar, 2, 1>;

}  // namespace wiper
