#include "algo/planner/transition_routes.hpp"

#include <array>
#include <cmath>

#include "planner_shapes.hpp"
#include "unit_test.hpp"

namespace {

using Point = wiper::Point2<float>;
using Region = wiper::Region<float, 16, 4, 2048>;
using Router = wiper::TransitionRouter<float, 16, 4, 2048>;
using Via = wiper::StaticVector<Point, 32>;

Region g_region;
Router g_router;

// A 1 m × 1 m table on a 40-cell raster. The wall stands between x = 0.45 and 0.55 from the
// top edge down to y = 0.2, leaving a gap at the bottom; the splitter cuts the table in two.
const auto g_wall = wiper::test::rectangle<float>(0.45, 0.2, 0.55, 1.0);
const auto g_splitter = wiper::test::rectangle<float>(0.45, 0.0, 0.55, 1.0);

void make_table(const std::array<Point, 4>& keep_out) {
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 1.0, 1.0);
  const std::array<std::span<const Point>, 1> keep_outs{keep_out};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 40;
  WIPER_ASSERT(Region::from_polygons(table, keep_outs, options, g_region) == wiper::Status::ok);
}

double polyline_length(const Point& a, const Via& via, const Point& b) {
  double length = 0.0;
  Point from = a;
  for (const Point& p : via) {
    length += static_cast<double>((p - from).norm());
    from = p;
  }
  return length + static_cast<double>((b - from).norm());
}

// The smallest distance of the polyline a → via → b from the wall (sampled every 1 mm).
double polyline_clearance(const Point& a, const Via& via, const Point& b) {
  double nearest = 1e300;
  Point from = a;
  for (std::size_t k = 0; k <= via.size(); ++k) {
    const Point to = k < via.size() ? via[k] : b;
    const double d = wiper::test::Geometry::segment_clearance(
        std::span<const Point>(g_wall), static_cast<double>(from.x()),
        static_cast<double>(from.y()), static_cast<double>(to.x()), static_cast<double>(to.y()),
        0.001);
    nearest = d < nearest ? d : nearest;
    from = to;
  }
  return nearest;
}

wiper::Status route_across_the_wall(float clearance, const Point& a, const Point& b, Via& via,
                                    float& length) {
  make_table(g_wall);
  WIPER_ASSERT(g_router.build(g_region, clearance) == wiper::Status::ok);
  return g_router.route(a, b, via, length);
}

}  // namespace

TEST_GROUP(TransitionRoutes){};

TEST(TransitionRoutes, AClearTransitionIsTheStraightSegment) {
  make_table(g_wall);
  CHECK_EQUAL(wiper::Status::ok, g_router.build(g_region, 0.0f));
  Via via;
  float length = 0.0f;
  CHECK_EQUAL(wiper::Status::ok, g_router.route(Point(0.1f, 0.1f), Point(0.3f, 0.9f), via, length));
  UNSIGNED_LONGS_EQUAL(0, via.size());
  DOUBLES_EQUAL(std::sqrt(0.04 + 0.64), static_cast<double>(length), 1e-6);
}

TEST(TransitionRoutes, ABlockedTransitionGoesRoundTheWallNearlyAsShortAsTheTautString) {
  const Point a(0.1f, 0.6f);
  const Point b(0.9f, 0.6f);
  Via via;
  float length = 0.0f;
  CHECK_EQUAL(wiper::Status::ok, route_across_the_wall(0.0f, a, b, via, length));
  CHECK(via.size() >= 2);
  CHECK(polyline_clearance(a, via, b) > 0.0);
  DOUBLES_EQUAL(polyline_length(a, via, b), static_cast<double>(length), 1e-5);
  // The shortest way: a → (0.45, 0.2) → (0.55, 0.2) → b, by hand.
  const double taut = 2.0 * std::sqrt(0.35 * 0.35 + 0.4 * 0.4) + 0.1;
  CHECK(static_cast<double>(length) >= taut - 1e-6);
  CHECK(static_cast<double>(length) <= taut * 1.05);
}

TEST(TransitionRoutes, ARouteKeepsTheToolRadiusFromTheWall) {
  const Point a(0.1f, 0.6f);
  const Point b(0.9f, 0.6f);
  Via via;
  float length = 0.0f;
  CHECK_EQUAL(wiper::Status::ok, route_across_the_wall(0.04f, a, b, via, length));
  CHECK(polyline_clearance(a, via, b) >= 0.04 - 1e-6);
}

TEST(TransitionRoutes, AWallAcrossTheTableLeavesNoRoute) {
  make_table(g_splitter);
  CHECK_EQUAL(wiper::Status::ok, g_router.build(g_region, 0.0f));
  Via via;
  float length = 0.0f;
  CHECK_EQUAL(wiper::Status::unreachable,
              g_router.route(Point(0.1f, 0.5f), Point(0.9f, 0.5f), via, length));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              g_router.route(Point(NAN, 0.5f), Point(0.9f, 0.5f), via, length));
  CHECK_EQUAL(wiper::Status::out_of_range, g_router.build(g_region, -0.1f));
}

TEST(TransitionRoutes, ASearchLeavesNothingBehindForTheNext) {
  // The splitter cuts the table in two and a block stands on its left half. An unreachable
  // search floods the whole left half; the routes after it (round the block, either way) must
  // be those of a router built afresh for each.
  const auto table = wiper::test::rectangle<float>(0.0, 0.0, 1.0, 1.0);
  const auto block = wiper::test::rectangle<float>(0.15, 0.0, 0.25, 0.7);
  const std::array<std::span<const Point>, 2> keep_outs{g_splitter, block};
  wiper::RegionOptions<float> options;
  options.cells_along_longer_side = 40;
  CHECK_EQUAL(wiper::Status::ok, Region::from_polygons(table, keep_outs, options, g_region));
  CHECK_EQUAL(wiper::Status::ok, g_router.build(g_region, 0.0f));
  static Router fresh;
  const std::array<std::array<Point, 2>, 4> pairs{{{Point(0.05f, 0.3f), Point(0.35f, 0.3f)},
                                                   {Point(0.35f, 0.1f), Point(0.05f, 0.5f)},
                                                   {Point(0.05f, 0.2f), Point(0.4f, 0.05f)},
                                                   {Point(0.3f, 0.2f), Point(0.1f, 0.1f)}}};
  Via via;
  float length = 0.0f;
  for (const auto& pair : pairs) {
    CHECK_EQUAL(wiper::Status::unreachable,
                g_router.route(Point(0.05f, 0.9f), Point(0.9f, 0.9f), via, length));
    CHECK_EQUAL(wiper::Status::ok, g_router.route(pair[0], pair[1], via, length));
    CHECK(via.size() >= 1);  // round the block
    CHECK_EQUAL(wiper::Status::ok, fresh.build(g_region, 0.0f));
    Via fresh_via;
    float fresh_length = 0.0f;
    CHECK_EQUAL(wiper::Status::ok, fresh.route(pair[0], pair[1], fresh_via, fresh_length));
    DOUBLES_EQUAL(static_cast<double>(fresh_length), static_cast<double>(length), 0.0);
    UNSIGNED_LONGS_EQUAL(fresh_via.size(), via.size());
    for (std::size_t k = 0; k < via.size(); ++k) {
      CHECK((via[k] - fresh_via[k]).norm() == 0.0f);
    }
  }
}
