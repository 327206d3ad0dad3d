#include "algo/planner/raster_resolution.hpp"

#include <array>
#include <cmath>

#include "planner_shapes.hpp"
#include "unit_test.hpp"

namespace {

using Point = wiper::Point2<float>;
using Extent = wiper::FootprintExtent<float>;

wiper::RasterRequest request(std::size_t cells, std::size_t rows) {
  wiper::RasterRequest r;
  r.max_cells = cells;
  r.max_sprite_rows = rows;
  return r;
}

}  // namespace

TEST_GROUP(RasterResolution){};

// A 0.3 × 0.1 m rectangle: the narrowest width is its shorter side, the diameter its diagonal.
TEST(RasterResolution, TheExtentOfARectangleIsItsShorterSideAndItsDiagonal) {
  const auto box = wiper::test::rectangle<float>(0.0, 0.0, 0.3, 0.1);
  const wiper::Result<Extent> extent = wiper::extent_of<float>(box);
  CHECK(extent.ok());
  DOUBLES_EQUAL(0.1, extent->narrowest_m, 1e-6);
  DOUBLES_EQUAL(std::sqrt(0.1), extent->diameter_m, 1e-6);
  // A disc's 64-gon: both are (nearly) its diameter.
  const auto disc = wiper::test::ellipse<float, 64>(0.0, 0.0, 0.05, 0.05);
  const wiper::Result<Extent> round = wiper::extent_of<float>(disc);
  DOUBLES_EQUAL(0.1, round->narrowest_m, 0.1 * (1.0 - std::cos(3.14159265358979 / 64.0)) + 1e-6);
  DOUBLES_EQUAL(0.1, round->diameter_m, 1e-6);
}

TEST(RasterResolution, BadFootprintsAreRefused) {
  const std::array<Point, 2> two{Point(0.0f, 0.0f), Point(1.0f, 0.0f)};
  CHECK_EQUAL(wiper::Status::too_few_vertices, wiper::extent_of<float>(two).status());
  const std::array<Point, 3> line{Point(0.0f, 0.0f), Point(1.0f, 0.0f), Point(2.0f, 0.0f)};
  CHECK_EQUAL(wiper::Status::zero_area, wiper::extent_of<float>(line).status());
  const std::array<Point, 3> nan{Point(0.0f, 0.0f), Point(NAN, 0.0f), Point(0.0f, 1.0f)};
  CHECK_EQUAL(wiper::Status::non_finite_input, wiper::extent_of<float>(nan).status());
}

// The footprint 0.1 m across at scale 0.9 and 16 cells across it: cells of 0.09 / 16 m, so
// ⌈1.0 / 0.005625⌉ = 178 along a 1.0 m side (the 0.5 m side then 89 whole cells); 24 across
// with keep-outs: ⌈1.0 / 0.00375⌉ = 267, where the 0.5 m side would be 133.5 cells, so 268.
TEST(RasterResolution, TheCellIsAFixedShareOfTheFootprint) {
  const Extent footprint{0.1f, 0.15f};
  const auto cells = wiper::cells_along_longer_side_for(1.0f, 0.5f, footprint, 0.9f, 1.3f, false,
                                                        request(1u << 17, 128));
  LONGS_EQUAL(178, *cells);
  const auto finer = wiper::cells_along_longer_side_for(0.5f, 1.0f, footprint, 0.9f, 1.3f, true,
                                                        request(1u << 17, 128));
  LONGS_EQUAL(268, *finer);
}

// The shorter side in whole cells where a raster up to an eighth finer allows: 0.7 m against
// 1.0 m wants n·0.7 whole, n a multiple of 10 from 178 on: 180 (126 rows). A side no n up to
// 178 + 22 fits whole (1/√2 m) takes the n of the least slack.
TEST(RasterResolution, TheShorterSideIsFittedInWholeCellsWhereAFinerRasterAllows) {
  const Extent footprint{0.1f, 0.15f};
  LONGS_EQUAL(180, *wiper::cells_along_longer_side_for(1.0f, 0.7f, footprint, 0.9f, 1.3f, false,
                                                       request(1u << 17, 128)));
  const float side = 0.70710678f;
  const int n = *wiper::cells_along_longer_side_for(1.0f, side, footprint, 0.9f, 1.3f, false,
                                                    request(1u << 17, 128));
  auto slack = [side](int k) {
    const double rows = static_cast<double>(side) * k;
    return std::ceil(rows - 1e-9) - rows;
  };
  CHECK(n >= 178 && n <= 178 + 22);
  for (int k = 178; k <= 178 + 22; ++k) {
    CHECK(slack(n) <= slack(k) + 1e-6);
  }
}

// Capacities make it coarser: n · ⌈n / 2⌉ ≤ 1000 cells gives 44 (45 · 23 = 1035), and a copy
// of 0.15 · 1.3 m spanning at most 10 − 2 rows needs cells of ≥ 0.024375 m: 41 along 1.0 m.
TEST(RasterResolution, TheCapacitiesBoundTheRaster) {
  const Extent footprint{0.1f, 0.15f};
  LONGS_EQUAL(44, *wiper::cells_along_longer_side_for(1.0f, 0.5f, footprint, 0.9f, 1.3f, false,
                                                      request(1000, 128)));
  LONGS_EQUAL(41, *wiper::cells_along_longer_side_for(1.0f, 0.5f, footprint, 0.9f, 1.3f, false,
                                                      request(1u << 17, 10)));
}

TEST(RasterResolution, BadRequestsAreRefused) {
  const Extent footprint{0.1f, 0.15f};
  const auto big = request(1u << 17, 128);
  CHECK_EQUAL(
      wiper::Status::non_finite_input,
      wiper::cells_along_longer_side_for(NAN, 0.5f, footprint, 0.9f, 1.3f, false, big).status());
  CHECK_EQUAL(
      wiper::Status::out_of_range,
      wiper::cells_along_longer_side_for(0.0f, 0.5f, footprint, 0.9f, 1.3f, false, big).status());
  CHECK_EQUAL(
      wiper::Status::out_of_range,
      wiper::cells_along_longer_side_for(1.0f, 0.5f, footprint, 1.3f, 0.9f, false, big).status());
  CHECK_EQUAL(
      wiper::Status::out_of_range,
      wiper::cells_along_longer_side_for(1.0f, 0.5f, footprint, 0.9f, 1.3f, false, request(2, 128))
          .status());
}
