#include "algo/geometry/convex_hull.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Hull = wiper::ConvexHull<double, 256>;
using Point = Hull::Point;

Hull g_hull;  // static: 6 KiB of buffers

bool contains_point(std::span<const Point> candidates, const Point& p) {
  for (const Point& c : candidates) {
    if (c == p) {
      return true;
    }
  }
  return false;
}

std::array<Point, 256> g_reference{};

// Counter-clockwise hull from the lowest-then-leftmost point; collinear points skipped by
// always taking the farthest candidate.
std::size_t jarvis_march(std::span<const Point> points, std::array<Point, 256>& out) {
  std::size_t start = 0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i].y() < points[start].y() ||
        (points[i].y() == points[start].y() && points[i].x() < points[start].x())) {
      start = i;
    }
  }
  std::size_t count = 0;
  std::size_t current = start;
  do {
    out[count++] = points[current];
    std::size_t next = current == 0 ? 1 : 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (i == current) {
        continue;
      }
      const double turn = Hull::cross(points[current], points[next], points[i]);
      const bool farther = (points[i] - points[current]).squaredNorm() >
                           (points[next] - points[current]).squaredNorm();
      if (turn < 0.0 || (turn == 0.0 && farther)) {
        next = i;
      }
    }
    current = next;
  } while (current != start && count < out.size());
  return count;
}

}  // namespace

TEST_GROUP(ConvexHull){};

TEST(ConvexHull, ASquareWithPointsInsideAndOnItsEdges) {
  const std::array<Point, 9> points{Point(0.5, 0.5), Point(1, 1),   Point(0, 0),
                                    Point(1, 0),     Point(0.5, 0), Point(0, 1),
                                    Point(0.2, 0.7), Point(1, 0.5), Point(0.9, 0.1)};
  Hull::Vertices hull;
  CHECK_EQUAL(wiper::Status::ok, g_hull.compute(points, hull));
  UNSIGNED_LONGS_EQUAL(4, hull.size());
  // Counter-clockwise from the lowest-leftmost corner; edge midpoints dropped.
  CHECK(hull[0] == Point(0, 0));
  CHECK(hull[1] == Point(1, 0));
  CHECK(hull[2] == Point(1, 1));
  CHECK(hull[3] == Point(0, 1));
}

TEST(ConvexHull, RandomCloudsAgainstBruteForce) {
  wiper::test::Xorshift32 noise{2024u};
  std::array<Point, 200> points{};
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial) * 9;
    for (std::size_t i = 0; i < n; ++i) {
      points[i] = Point(noise.signed_unit(), 0.4 * noise.signed_unit());
    }
    const std::span<const Point> cloud(points.data(), n);
    Hull::Vertices hull;
    CHECK_EQUAL(wiper::Status::ok, g_hull.compute(cloud, hull));
    // Every vertex is an input point and every turn is to the left (strictly convex) ...
    for (std::size_t i = 0; i < hull.size(); ++i) {
      CHECK(contains_point(cloud, hull[i]));
      const Point& a = hull[i];
      const Point& b = hull[(i + 1) % hull.size()];
      const Point& c = hull[(i + 2) % hull.size()];
      CHECK(Hull::cross(a, b, c) > 0.0);
    }
    // ... and no input point lies outside any edge.
    for (const Point& p : cloud) {
      for (std::size_t i = 0; i < hull.size(); ++i) {
        CHECK(Hull::cross(hull[i], hull[(i + 1) % hull.size()], p) >= -1e-12);
      }
    }
    // Reference: gift wrapping (Jarvis march), a different algorithm on the same exact
    // predicate, must visit the same vertices in the same order.
    const std::size_t reference = jarvis_march(cloud, g_reference);
    UNSIGNED_LONGS_EQUAL(reference, hull.size());
    for (std::size_t i = 0; i < reference && i < hull.size(); ++i) {
      CHECK(g_reference[i] == hull[i]);
    }
  }
}

TEST(ConvexHull, RefusesBadPointSets) {
  Hull::Vertices hull;
  CHECK_EQUAL(wiper::Status::empty_input, g_hull.compute({}, hull));
  const std::array<Point, 3> collinear{Point(0, 0), Point(1, 1), Point(2, 2)};
  CHECK_EQUAL(wiper::Status::degenerate_input, g_hull.compute(collinear, hull));
  const std::array<Point, 3> nan{Point(0, 0), Point(1, std::numeric_limits<double>::quiet_NaN()),
                                 Point(2, 0)};
  CHECK_EQUAL(wiper::Status::non_finite_input, g_hull.compute(nan, hull));
  static std::array<Point, 257> too_many{};
  CHECK_EQUAL(wiper::Status::over_capacity, g_hull.compute(too_many, hull));
  CHECK(hull.empty());
}
