#include "algo/control/table_frame.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

using Frame = wiper::TableFrame<double>;
using V = Frame::Vector3;

}  // namespace

TEST_GROUP(TableFrame){};

TEST(TableFrame, PlaneCoordinatesRoundTripAndTheAxesAreOrthonormal) {
  // A tilted table 0.2 m in front of the arm: normal (0, 0.6, 0.8), x roughly along base x.
  const Frame frame = Frame::create(V(0.5, -0.2, 0.1), V(0.0, 0.6, 0.8), V(1.0, 0.1, 0.0)).value();
  DOUBLES_EQUAL(1.0, frame.u().norm(), 1e-12);
  DOUBLES_EQUAL(1.0, frame.v().norm(), 1e-12);
  DOUBLES_EQUAL(0.0, frame.u().dot(frame.normal()), 1e-12);
  DOUBLES_EQUAL(0.0, frame.u().dot(frame.v()), 1e-12);
  DOUBLES_EQUAL(1.0, frame.u().cross(frame.v()).dot(frame.normal()), 1e-12);  // right-handed
  const V p = frame.to_world(0.3, -0.15, 0.02);
  const V back = frame.to_plane(p);
  DOUBLES_EQUAL(0.3, back.x(), 1e-12);
  DOUBLES_EQUAL(-0.15, back.y(), 1e-12);
  DOUBLES_EQUAL(0.02, back.z(), 1e-12);
  // Distances in the plane are distances in the world.
  DOUBLES_EQUAL(std::hypot(0.3, 0.15), (frame.to_world(0.3, -0.15) - frame.origin()).norm(), 1e-12);
  // The tool presses into the table: its z is −n, and the rotation is proper.
  const Frame::Matrix3 r = frame.tool_rotation();
  CHECK((r.col(2) + frame.normal()).norm() < 1e-12);
  DOUBLES_EQUAL(1.0, r.determinant(), 1e-12);
  CHECK((r.transpose() * r - Frame::Matrix3::Identity()).norm() < 1e-12);
}

TEST(TableFrame, DegenerateAndNonFiniteFramesAreRefused) {
  CHECK_EQUAL(wiper::Status::degenerate_input,
              Frame::create(V::Zero(), V::Zero(), V::UnitX()).status());
  CHECK_EQUAL(wiper::Status::degenerate_input,
              Frame::create(V::Zero(), V::UnitZ(), V(0.0, 0.0, 2.0)).status());
  CHECK_EQUAL(
      wiper::Status::non_finite_input,
      Frame::create(V(std::numeric_limits<double>::quiet_NaN(), 0, 0), V::UnitZ(), V::UnitX())
          .status());
}
