#include "algo/geometry/hull_simplification.hpp"

#include <array>
#include <cmath>

#include "planner_shapes.hpp"
#include "unit_test.hpp"

namespace {

using Point = wiper::Point2<double>;
constexpr std::size_t kDense = 2000;
using Simplifier = wiper::HullSimplifier<double, kDense, 64>;

Simplifier g_simplifier;
std::array<Point, kDense> g_circle;

double area(std::span<const Point> polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point& a = polygon[i];
    const Point& b = polygon[(i + 1) % polygon.size()];
    twice += a.x() * b.y() - b.x() * a.y();
  }
  return twice / 2.0;
}

}  // namespace

TEST_GROUP(HullSimplification){};

TEST(HullSimplification, ADenseHullBecomesAnInscribedPolygonOfNearlyTheSameArea) {
  wiper::test::fill_ellipse(std::span<Point>(g_circle), 0.3, -0.2, 0.125, 0.075);
  wiper::StaticVector<Point, 64> out;
  CHECK_EQUAL(wiper::Status::ok, g_simplifier.simplify(g_circle, out));
  UNSIGNED_LONGS_EQUAL(64, out.size());
  // A subset of the input, in its order (so still counter-clockwise and convex) …
  std::size_t at = 0;
  for (const Point& p : out) {
    while (at < kDense && !(g_circle[at] == p)) {
      ++at;
    }
    CHECK(at < kDense);
  }
  // … losing about what a regular 64-gon loses against the ellipse, 1 − sin(2π/64)·64/(2π).
  const double kept = area(out.span()) / area(g_circle);
  CHECK(kept < 1.0);
  CHECK(kept > 1.0 - 0.0025);
}

TEST(HullSimplification, ASmallHullIsKeptAsIs) {
  const auto square = wiper::test::rectangle<double>(0, 0, 1, 2);
  wiper::StaticVector<Point, 64> out;
  CHECK_EQUAL(wiper::Status::ok, g_simplifier.simplify(square, out));
  UNSIGNED_LONGS_EQUAL(4, out.size());
  CHECK(out[2] == square[2]);
}

TEST(HullSimplification, BadInputIsRefused) {
  const auto square = wiper::test::rectangle<double>(0, 0, 1, 2);
  wiper::StaticVector<Point, 64> out;
  CHECK_EQUAL(wiper::Status::empty_input,
              g_simplifier.simplify(std::span<const Point>(square.data(), 2), out));
  static wiper::HullSimplifier<double, 3, 3> tiny;  // takes at most 3 vertices in
  wiper::StaticVector<Point, 3> small;
  CHECK_EQUAL(wiper::Status::over_capacity, tiny.simplify(square, small));
}
