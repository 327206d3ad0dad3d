#include "algo/geometry/polygon.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

using Polygon = wiper::Polygon<double, 16>;
using Point = Polygon::Point;

}  // namespace

TEST_GROUP(Polygon){};

TEST(Polygon, KeepsACounterClockwiseOutlineAndItsArea) {
  const std::array<Point, 4> clockwise{Point(0, 0), Point(0, 0.8), Point(1.2, 0.8), Point(1.2, 0)};
  const Polygon table = Polygon::create(clockwise).value();
  DOUBLES_EQUAL(0.96, table.signed_area(), 1e-12);  // reversed to counter-clockwise
  CHECK(table.contains(Point(0.6, 0.4)));
  CHECK_FALSE(table.contains(Point(1.3, 0.4)));
  const wiper::Box<double> box = table.bounds();
  DOUBLES_EQUAL(1.2, box.max_x, 0.0);
  DOUBLES_EQUAL(0.8, box.max_y, 0.0);
}

TEST(Polygon, ANonConvexOutlineContainsWhatItShould) {
  // An L-shaped worktop.
  const std::array<Point, 6> l_shape{Point(0, 0),     Point(2, 0),     Point(2, 0.6),
                                     Point(0.6, 0.6), Point(0.6, 1.5), Point(0, 1.5)};
  const Polygon worktop = Polygon::create(l_shape).value();
  DOUBLES_EQUAL(2.0 * 0.6 + 0.6 * 0.9, worktop.signed_area(), 1e-12);
  CHECK(worktop.contains(Point(1.5, 0.3)));
  CHECK(worktop.contains(Point(0.3, 1.2)));
  CHECK_FALSE(worktop.contains(Point(1.5, 1.2)));  // the notch
  CHECK(worktop.touches({1.9, 0.5, 2.5, 0.7}));    // a box over its corner
  CHECK_FALSE(worktop.touches({1.0, 1.0, 1.5, 1.4}));
  CHECK(worktop.touches({-1.0, -1.0, 3.0, 3.0}));  // a box around all of it
  CHECK(worktop.touches({0.1, 0.1, 0.2, 0.2}));    // a box inside it
}

TEST(Polygon, RefusesBadOutlines) {
  const std::array<Point, 2> two{Point(0, 0), Point(1, 0)};
  CHECK_EQUAL(wiper::Status::too_few_vertices, Polygon::create(two).status());
  const std::array<Point, 3> collinear{Point(0, 0), Point(1, 0), Point(2, 0)};
  CHECK_EQUAL(wiper::Status::zero_area, Polygon::create(collinear).status());
  const std::array<Point, 4> bow_tie{Point(0, 0), Point(1, 1), Point(1, 0), Point(0, 1)};
  CHECK_EQUAL(wiper::Status::self_intersecting, Polygon::create(bow_tie).status());
  const std::array<Point, 5> spike{Point(0, 0), Point(2, 0), Point(2, 1), Point(1, 1),
                                   Point(2.5, 1)};  // folds back along the top edge
  CHECK_EQUAL(wiper::Status::self_intersecting, Polygon::create(spike).status());
  // A repeated first vertex gives the collinearity test no direction: a quadrilateral of no
  // area, not a line, whose zero-length edge touches its neighbours' neighbours (found by
  // tests/fuzz/region_fuzz; it was zero_area).
  const std::array<Point, 5> repeated{Point(-1, -1), Point(-1, -1), Point(1, 0), Point(2, -1),
                                      Point(0, 0)};
  CHECK_EQUAL(wiper::Status::self_intersecting, Polygon::create(repeated).status());
  const std::array<Point, 4> one_point{Point(1, 1), Point(1, 1), Point(1, 1), Point(1, 1)};
  CHECK_EQUAL(wiper::Status::zero_area, Polygon::create(one_point).status());
  const std::array<Point, 4> on_a_line{Point(1, 1), Point(1, 1), Point(2, 2), Point(3, 3)};
  CHECK_EQUAL(wiper::Status::zero_area, Polygon::create(on_a_line).status());
  const std::array<Point, 3> nan{Point(0, 0), Point(1, std::numeric_limits<double>::quiet_NaN()),
                                 Point(0, 1)};
  CHECK_EQUAL(wiper::Status::non_finite_input, Polygon::create(nan).status());
  std::array<Point, 17> many{};
  for (std::size_t i = 0; i < many.size(); ++i) {
    const double angle = 6.283185307179586 * static_cast<double>(i) / many.size();
    many[i] = Point(std::cos(angle), std::sin(angle));
  }
  CHECK_EQUAL(wiper::Status::over_capacity, Polygon::create(many).status());
}

// A closed path is a line, not an area: a keep-out inside its loop is as far from it as its
// nearest point; the path's polygon (within()) holds it.
TEST(Polygon, APathKeepsClearOfAPolygonInsideItsLoop) {
  const std::array<Point, 4> square{Point(-0.01, -0.01), Point(0.01, -0.01), Point(0.01, 0.01),
                                    Point(-0.01, 0.01)};
  const Polygon cup = Polygon::create(square).value();
  std::array<Point, 64> loop{};
  for (std::size_t k = 0; k < loop.size(); ++k) {
    const double angle = 6.283185307179586 * static_cast<double>(k) / 64.0;
    loop[k] = Point(0.05 * std::cos(angle), 0.05 * std::sin(angle));
  }
  // The square's corners lie 1.41 cm from its centre: the loop is 3.59 cm from them.
  CHECK_FALSE(cup.path_within(loop, 0.035));
  CHECK(cup.path_within(loop, 0.037));
  CHECK(cup.within(loop, 0.0));
  // Beside it, through it, from inside it.
  std::array<Point, 3> beside{Point(0.03, -0.05), Point(0.03, 0.05), Point(0.08, 0.0)};
  CHECK_FALSE(cup.path_within(beside, 0.019));
  CHECK(cup.path_within(beside, 0.021));
  std::array<Point, 3> through{Point(-0.05, 0.0), Point(0.05, 0.0), Point(0.0, 0.05)};
  CHECK(cup.path_within(through, 0.0));
  std::array<Point, 3> from_inside{Point(0.0, 0.0), Point(0.005, 0.0), Point(0.0, 0.005)};
  CHECK(cup.path_within(from_inside, 0.0));
  CHECK_FALSE(cup.path_within(std::span<const Point>{}, 1.0));
}
