#include "algo/control/reach_check.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "algo/control/arm_models.hpp"
#include "algo/control/impedance_parameters.hpp"
#include "algo/control/lwr4_cell.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
template <typename Scalar>
using Check = wiper::ReachCheck<Scalar, 7>;
template <typename Scalar>
using Point = wiper::Point2<Scalar>;

// The cell's default table: 0.58 m in front of the LWR4, 0.25 m up, plane x along base −y.
template <typename Scalar>
wiper::TableFrame<Scalar> table() {
  return wiper::Lwr4Cell<Scalar>::default_table();
}

template <typename Scalar>
wiper::KinematicChain<Scalar, 7> chain() {
  return wiper::KinematicChain<Scalar, 7>::create(wiper::arm_models::kuka_lwr4<Scalar>()).value();
}

template <typename Scalar>
Check<Scalar> check(const wiper::ReachLimits<Scalar>& limits = {}) {
  return Check<Scalar>::create(chain<Scalar>(), table<Scalar>(),
                               wiper::ImpedanceParameters<Scalar>{}.tool_length_m,
                               wiper::arm_models::kuka_lwr4_tool_down<Scalar>(), limits)
      .value();
}

// The reference: the smallest singular value of the tool Jacobian from Eigen's eigensolver on
// J·Jᵀ (σ² are its eigenvalues; Eigen's SVD costs a minute of compile per build), and the
// joint margin by walking the limits, at the posture the check found.
struct Reference {
  double singular_value;
  double margin_rad;
  Eigen::Vector3d tool;
  Eigen::Vector3d tool_z;
};

Reference reference_at(const Eigen::Matrix<double, 7, 1>& q) {
  const auto c = chain<double>();
  Eigen::Matrix<double, 6, 7> j;
  Eigen::Vector3d p;
  Eigen::Matrix3d r;
  wiper::tool_point_kinematics(c, q, wiper::ImpedanceParameters<double>{}.tool_length_m, j, p, r);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eigen(j * j.transpose());
  const auto model = wiper::arm_models::kuka_lwr4<double>();
  double margin = 1e9;
  for (std::size_t i = 0; i < 7; ++i) {
    margin =
        std::fmin(margin, std::fmin(q(static_cast<Eigen::Index>(i)) - model.position_min_rad[i],
                                    model.position_max_rad[i] - q(static_cast<Eigen::Index>(i))));
  }
  return {std::sqrt(eigen.eigenvalues()(0)), margin, p, r.col(2)};  // ascending
}

}  // namespace

TEST_GROUP(ReachCheck){};

TEST(ReachCheck, TheTableMiddleIsReachedWithTheToolDownAndItsFiguresMatchAnEigensolver) {
  const Check<float> reach = check<float>();
  Check<float>::Reach found{};
  CHECK_EQUAL(Status::ok, reach.at(Point<float>(0.05f, -0.02f), found));
  const Reference expected = reference_at(found.q.cast<double>());
  CHECK((expected.tool - table<double>().to_world(0.05, -0.02)).norm() < 1e-4);
  CHECK((expected.tool_z + Eigen::Vector3d::UnitZ()).norm() < 1e-3);  // pointing down
  DOUBLES_EQUAL(expected.singular_value, found.smallest_singular_value, 1e-3);
  DOUBLES_EQUAL(expected.margin_rad, found.joint_margin_rad, 1e-5);
  CHECK(found.smallest_singular_value > 0.1f);
}

TEST(ReachCheck, AStretchedArmIsRefusedForItsConditioningNotItsJoints) {
  // 0.2 m further out than the origin: the elbow nearly straight.
  const Check<float> reach = check<float>();
  Check<float>::Reach found{};
  CHECK_EQUAL(Status::unreachable, reach.at(Point<float>(0.0f, 0.2f), found));
  const Reference expected = reference_at(found.q.cast<double>());
  DOUBLES_EQUAL(expected.singular_value, found.smallest_singular_value, 1e-3);
  CHECK(found.smallest_singular_value < 0.1f);
  CHECK(found.joint_margin_rad > 0.15f);
  // Without the conditioning limit it is a pose the arm can take.
  wiper::ReachLimits<float> lenient;
  lenient.min_singular_value = 0.0f;
  CHECK_EQUAL(Status::ok, check<float>(lenient).at(Point<float>(0.0f, 0.2f), found));
}

TEST(ReachCheck, AFoldedElbowIsRefusedForItsJointMargin) {
  // 0.17 m nearer the arm: the elbow within the law's joint-limit zone of its 120° limit.
  const Check<float> reach = check<float>();
  Check<float>::Reach found{};
  CHECK_EQUAL(Status::unreachable, reach.at(Point<float>(0.0f, -0.17f), found));
  DOUBLES_EQUAL(reference_at(found.q.cast<double>()).margin_rad, found.joint_margin_rad, 1e-5);
  CHECK(found.joint_margin_rad < 0.15f);
  wiper::ReachLimits<float> lenient;
  lenient.joint_margin_rad = 0.0f;
  CHECK_EQUAL(Status::ok, check<float>(lenient).at(Point<float>(0.0f, -0.17f), found));
}

TEST(ReachCheck, BeyondTheArmIsUnreachableAndBadInputIsRefused) {
  const Check<float> reach = check<float>();
  Check<float>::Reach found{};
  CHECK_EQUAL(Status::unreachable, reach.at(Point<float>(0.3f, 0.25f), found));
  CHECK_EQUAL(Status::non_finite_input, reach.at(Point<float>(NAN, 0.0), found));
  wiper::ReachLimits<float> negative;
  negative.joint_margin_rad = -0.1f;
  CHECK_EQUAL(Status::out_of_range,
              Check<float>::create(chain<float>(), table<float>(), 0.05f,
                                   wiper::arm_models::kuka_lwr4_tool_down<float>(), negative)
                  .status());
  wiper::ReachLimits<float> not_a_number;
  not_a_number.min_singular_value = NAN;
  CHECK_EQUAL(Status::non_finite_input,
              Check<float>::create(chain<float>(), table<float>(), 0.05f,
                                   wiper::arm_models::kuka_lwr4_tool_down<float>(), not_a_number)
                  .status());
}
