#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "algo/core/scalar_math.hpp"
#include "algo/geometry/convex_hull.hpp"

namespace wiper::test {

/// Fills `points` counter-clockwise along the ellipse with centre (cx, cy) and semi-axes
/// (rx, ry), the first at angle `phase` (libm-free, so host and target get the same points).
template <typename Scalar>
void fill_ellipse(std::span<Point2<Scalar>> points, double cx, double cy, double rx, double ry,
                  double phase = 0.0) {
  for (std::size_t k = 0; k < points.size(); ++k) {
    double sine = 0.0;
    double cosine = 0.0;
    sin_cos(phase + 6.283185307179586 * static_cast<double>(k) / static_cast<double>(points.size()),
            sine, cosine);
    points[k] =
        Point2<Scalar>(static_cast<Scalar>(cx + rx * cosine), static_cast<Scalar>(cy + ry * sine));
  }
}

/// N points on an ellipse (see fill_ellipse), by value: for small N (it lives on the stack).
template <typename Scalar, std::size_t N>
std::array<Point2<Scalar>, N> ellipse(double cx, double cy, double rx, double ry,
                                      double phase = 0.0) {
  static_assert(N * sizeof(Point2<Scalar>) <= 1024, "fill a static array with fill_ellipse");
  std::array<Point2<Scalar>, N> points{};
  fill_ellipse(std::span<Point2<Scalar>>(points), cx, cy, rx, ry, phase);
  return points;
}

/// The axis-aligned rectangle [x0, x1] × [y0, y1], counter-clockwise.
template <typename Scalar>
std::array<Point2<Scalar>, 4> rectangle(double x0, double y0, double x1, double y1) {
  return {Point2<Scalar>(static_cast<Scalar>(x0), static_cast<Scalar>(y0)),
          Point2<Scalar>(static_cast<Scalar>(x1), static_cast<Scalar>(y0)),
          Point2<Scalar>(static_cast<Scalar>(x1), static_cast<Scalar>(y1)),
          Point2<Scalar>(static_cast<Scalar>(x0), static_cast<Scalar>(y1))};
}

/// Independent geometry oracles in double for the planner's tests.
struct Geometry {
  template <typename Point>
  static bool inside(std::span<const Point> polygon, double x, double y) {
    bool in = false;
    for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
      const double ax = static_cast<double>(polygon[i].x());
      const double ay = static_cast<double>(polygon[i].y());
      const double bx = static_cast<double>(polygon[j].x());
      const double by = static_cast<double>(polygon[j].y());
      if ((ay > y) != (by > y) && x < (bx - ax) * (y - ay) / (by - ay) + ax) {
        in = !in;
      }
    }
    return in;
  }

  /// Smallest distance from segment (ax, ay)-(bx, by) to the polygon, by sampling the segment
  /// finely (every `step` metres) against the polygon's edges and area: 0 if any sample is in.
  template <typename Point>
  static double segment_clearance(std::span<const Point> polygon, double ax, double ay, double bx,
                                  double by, double step) {
    const double length = sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    const int samples = 1 + static_cast<int>(length / step);
    double nearest = 1e300;
    for (int s = 0; s <= samples; ++s) {
      const double t = static_cast<double>(s) / samples;
      const double x = ax + t * (bx - ax);
      const double y = ay + t * (by - ay);
      if (inside(polygon, x, y)) {
        return 0.0;
      }
      for (std::size_t i = 0; i < polygon.size(); ++i) {
        const double px = static_cast<double>(polygon[i].x());
        const double py = static_cast<double>(polygon[i].y());
        const double qx = static_cast<double>(polygon[(i + 1) % polygon.size()].x());
        const double qy = static_cast<double>(polygon[(i + 1) % polygon.size()].y());
        const double dx = qx - px;
        const double dy = qy - py;
        double u = ((x - px) * dx + (y - py) * dy) / (dx * dx + dy * dy);
        u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
        const double ex = px + u * dx - x;
        const double ey = py + u * dy - y;
        const double d = sqrt(ex * ex + ey * ey);
        nearest = d < nearest ? d : nearest;
      }
    }
    return nearest;
  }

  /// Whether two polygons share a point: one's boundary, sampled every `step`, enters or
  /// touches the other (within 1e-9), or one holds the other's first vertex.
  template <typename PointA, typename PointB>
  static bool touch(std::span<const PointA> a, std::span<const PointB> b, double step) {
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto& p = a[i];
      const auto& q = a[(i + 1) % a.size()];
      if (segment_clearance(b, static_cast<double>(p.x()), static_cast<double>(p.y()),
                            static_cast<double>(q.x()), static_cast<double>(q.y()), step) < 1e-9) {
        return true;
      }
    }
    return inside(a, static_cast<double>(b[0].x()), static_cast<double>(b[0].y()));
  }
};

}  // namespace wiper::test
