#include "algo/primitives/planar_transform.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST_GROUP(PlanarTransform){};

TEST(PlanarTransform, DefaultIsTheIdentity) {
  const wiper::PlanarTransform<double> identity;
  const Eigen::Vector2d p(0.3, -0.2);
  const Eigen::Vector2d q = identity.apply(p);
  DOUBLES_EQUAL(0.3, q(0), 0.0);
  DOUBLES_EQUAL(-0.2, q(1), 0.0);
}

TEST(PlanarTransform, ScalesRotatesThenTranslates) {
  // Eq. (7) with s = 2, θ = 90°, t = (1, 0.5): (1, 0) → 2·(0, 1) + t.
  const auto h = wiper::PlanarTransform<double>::create(1.0, 0.5, kPi / 2, 2.0).value();
  const Eigen::Vector2d q = h.apply(Eigen::Vector2d(1.0, 0.0));
  DOUBLES_EQUAL(1.0, q(0), 1e-15);
  DOUBLES_EQUAL(2.5, q(1), 1e-15);
  DOUBLES_EQUAL(2.0, h.scale(), 1e-15);
}

TEST(PlanarTransform, AgreesWithItsHomogeneousMatrix) {
  const auto h = wiper::PlanarTransform<double>::create(-0.4, 0.25, 0.7, 1.2).value();
  const Eigen::Matrix3d m = h.homogeneous();
  for (double x = -0.2; x <= 0.2; x += 0.1) {
    const Eigen::Vector3d expected = m * Eigen::Vector3d(x, 0.5 * x + 0.1, 1.0);
    const Eigen::Vector2d q = h.apply(Eigen::Vector2d(x, 0.5 * x + 0.1));
    DOUBLES_EQUAL(expected(0), q(0), 1e-15);
    DOUBLES_EQUAL(expected(1), q(1), 1e-15);
    DOUBLES_EQUAL(1.0, expected(2), 0.0);
  }
}

TEST(PlanarTransform, PassesFurtherDegreesOfFreedomThrough) {
  const auto h = wiper::PlanarTransform<float>::create(1.0, 2.0, 0.3, 0.9).value();
  const Eigen::Vector3f q = h.apply(Eigen::Vector3f(0.0f, 0.0f, 0.42f));
  DOUBLES_EQUAL(1.0, static_cast<double>(q(0)), 1e-6);
  DOUBLES_EQUAL(2.0, static_cast<double>(q(1)), 1e-6);
  DOUBLES_EQUAL(0.42, static_cast<double>(q(2)), 1e-7);
}

TEST(PlanarTransform, RefusesBadParameters) {
  using H = wiper::PlanarTransform<double>;
  CHECK_EQUAL(wiper::Status::out_of_range, H::create(0.0, 0.0, 0.0, 0.0).status());
  CHECK_EQUAL(wiper::Status::out_of_range, H::create(0.0, 0.0, 0.0, -1.0).status());
  CHECK_EQUAL(wiper::Status::non_finite_input,
              H::create(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0, 1.0).status());
  CHECK_EQUAL(wiper::Status::non_finite_input,
              H::create(0.0, 0.0, std::numeric_limits<double>::infinity(), 1.0).status());
}
