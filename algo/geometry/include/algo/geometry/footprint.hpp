#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/geometry/convex_hull.hpp"

namespace wiper {

/// The area one copy of the stroke wipes: the convex hull of one period of the tool centre's
/// path (the paper's assumption, §III-A), optionally grown by the sponge's radius.
///
/// Growing is the Minkowski sum with a disk, approximated from inside: every hull vertex is
/// replaced by `ArcPoints` points on a circle of the radius around it, and the hull is taken
/// again. Points on the circle are inside the disk, so the result never claims area the sponge
/// does not wipe (the planner's coverage stays conservative). A grown hull has about n +
/// ArcPoints vertices: MaxVertices must hold that.
template <typename Scalar, std::size_t MaxVertices, std::size_t ArcPoints = 16>
class Footprint {
 public:
  using Hull = ConvexHull<Scalar, MaxVertices * ArcPoints>;
  using Vertices = typename ConvexHull<Scalar, MaxVertices>::Vertices;
  using Point = Point2<Scalar>;

  /// `path`: points of one period (e.g. the model sampled over φ), metres. tool_radius_m >= 0.
  /// Errors, `out` untouched: those of ConvexHull::compute (empty_input, over_capacity,
  /// non_finite_input, degenerate_input), out_of_range for a negative radius,
  /// non_finite_input for a NaN radius, over_capacity if the grown hull exceeds MaxVertices.
  Status compute(std::span<const Point> path, Scalar tool_radius_m, Vertices& out) {
    if (!is_finite(tool_radius_m)) {
      return Status::non_finite_input;
    }
    if (tool_radius_m < Scalar(0)) {
      return Status::out_of_range;
    }
    if (path.size() > MaxVertices * ArcPoints) {
      return Status::over_capacity;
    }
    typename Hull::Vertices hull;
    WIPER_TRY(hull_.compute(path, hull));
    if (tool_radius_m > Scalar(0)) {
      if (hull.size() > MaxVertices) {
        return Status::over_capacity;
      }
      std::size_t count = 0;
      for (const Point& v : hull) {
        for (std::size_t k = 0; k < ArcPoints; ++k) {
          double sine = 0.0;
          double cosine = 0.0;
          sin_cos(6.283185307179586 * static_cast<double>(k) / ArcPoints, sine, cosine);
          grown_[count++] = v + Point(static_cast<Scalar>(cosine) * tool_radius_m,
                                      static_cast<Scalar>(sine) * tool_radius_m);
        }
      }
      WIPER_TRY(hull_.compute(std::span<const Point>(grown_.data(), count), hull));
    }
    if (hull.size() > MaxVertices) {
      return Status::over_capacity;
    }
    out.clear();
    for (const Point& p : hull) {
      WIPER_TRY(out.push_back(p));
    }
    return Status::ok;
  }

 private:
  Hull hull_;
  std::array<Point, MaxVertices * ArcPoints> grown_{};
};

}  // namespace wiper
