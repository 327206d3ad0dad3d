#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "algo/core/point2.hpp"
#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"

namespace wiper {

/// The convex hull of a point set by Andrew's monotone chain: vertices counter-clockwise, the
/// lowest-then-leftmost first, collinear points on edges dropped. O(n log n), no heap: the
/// sorted copy of the input lives in the object (Capacity points).
template <typename Scalar, std::size_t Capacity>
class ConvexHull {
 public:
  using Point = Point2<Scalar>;
  using Vertices = StaticVector<Point, Capacity>;

  /// empty_input for no points, over_capacity for more than Capacity, non_finite_input for
  /// NaN/Inf, degenerate_input if all points are collinear (no area). `hull` is untouched on
  /// error.
  Status compute(std::span<const Point> points, Vertices& hull) {
    if (points.empty()) {
      return Status::empty_input;
    }
    if (points.size() > Capacity) {
      return Status::over_capacity;
    }
    for (const Point& p : points) {
      if (!is_finite(p.x()) || !is_finite(p.y())) {
        return Status::non_finite_input;
      }
    }
    std::copy(points.begin(), points.end(), sorted_.begin());
    const auto end = sorted_.begin() + static_cast<std::ptrdiff_t>(points.size());
    std::sort(sorted_.begin(), end, [](const Point& a, const Point& b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    });
    const std::size_t n = points.size();
    // Lower chain left to right, then upper chain right to left; pop while not turning left.
    std::size_t k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (k >= 2 && cross(chain_[k - 2], chain_[k - 1], sorted_[i]) <= Scalar(0)) {
        --k;
      }
      chain_[k++] = sorted_[i];
    }
    for (std::size_t i = n - 1, lower = k + 1; i-- > 0;) {
      while (k >= lower && cross(chain_[k - 2], chain_[k - 1], sorted_[i]) <= Scalar(0)) {
        --k;
      }
      chain_[k++] = sorted_[i];
    }
    const std::size_t count = k - 1;  // the last point repeats the first
    if (count < 3) {
      return Status::degenerate_input;
    }
    // Rotate so the lowest (then leftmost) vertex comes first.
    std::size_t first = 0;
    for (std::size_t i = 1; i < count; ++i) {
      if (chain_[i].y() < chain_[first].y() ||
          (chain_[i].y() == chain_[first].y() && chain_[i].x() < chain_[first].x())) {
        first = i;
      }
    }
    hull.clear();
    for (std::size_t i = 0; i < count; ++i) {
      const Status pushed = hull.push_back(chain_[(first + i) % count]);
      WIPER_ASSERT(pushed == Status::ok);  // count <= n <= Capacity
    }
    return Status::ok;
  }

  /// (b − a) × (c − a): positive when a → b → c turns left (counter-clockwise).
  static Scalar cross(const Point& a, const Point& b, const Point& c) {
    return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
  }

 private:
  std::array<Point, Capacity> sorted_{};
  std::array<Point, Capacity + 1> chain_{};  // a chain may hold n + 1 points before trimming
};

}  // namespace wiper
