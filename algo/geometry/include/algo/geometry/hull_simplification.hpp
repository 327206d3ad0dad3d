#pragma once

#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/geometry/convex_hull.hpp"

namespace wiper {

/// Reduces a convex polygon to at most MaxVertices vertices by dropping, one at a time, the
/// vertex whose triangle with its neighbours has the least area. The result keeps a subset of
/// the vertices, so it lies inside the original: a footprint is never overstated (a smooth
/// stroke's hull of 2 000 points loses a few parts in 10⁴ of its area at 64 vertices).
/// `hull` is counter-clockwise and convex (ConvexHull's output). Errors, `out` untouched:
/// empty_input (< 3 vertices), out_of_range (MaxVertices < 3), over_capacity (more than
/// MaxInput vertices).
template <typename Scalar, std::size_t MaxInput, std::size_t MaxVertices>
class HullSimplifier {
 public:
  using Point = Point2<Scalar>;

  Status simplify(std::span<const Point> hull, StaticVector<Point, MaxVertices>& out) {
    static_assert(MaxVertices >= 3, "a polygon needs 3 vertices");
    if (hull.size() < 3) {
      return Status::empty_input;
    }
    if (hull.size() > MaxInput) {
      return Status::over_capacity;
    }
    const std::size_t n = hull.size();
    for (std::size_t i = 0; i < n; ++i) {
      next_[i] = (i + 1) % n;
      previous_[i] = (i + n - 1) % n;
      alive_[i] = true;
    }
    std::size_t remaining = n;
    std::size_t start = 0;
    while (remaining > MaxVertices) {
      // O(n) scan per removal: simple, and the planner does this once per plan.
      std::size_t weakest = start;
      Scalar least = Scalar(0);
      bool first = true;
      std::size_t i = start;
      do {
        const Scalar area = triangle_area(hull[previous_[i]], hull[i], hull[next_[i]]);
        if (first || area < least) {
          least = area;
          weakest = i;
          first = false;
        }
        i = next_[i];
      } while (i != start);
      next_[previous_[weakest]] = next_[weakest];
      previous_[next_[weakest]] = previous_[weakest];
      alive_[weakest] = false;
      start = next_[weakest];
      --remaining;
    }
    out.clear();
    for (std::size_t k = 0; k < n; ++k) {
      if (alive_[k]) {
        WIPER_TRY(out.push_back(hull[k]));
      }
    }
    return Status::ok;
  }

 private:
  static Scalar triangle_area(const Point& a, const Point& b, const Point& c) {
    const Scalar twice = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    return twice < Scalar(0) ? -twice : twice;
  }

  std::array<std::size_t, MaxInput> next_{};
  std::array<std::size_t, MaxInput> previous_{};
  std::array<bool, MaxInput> alive_{};
};

}  // namespace wiper
