#include "algo/control/kinematic_chain.hpp"

#include <cmath>
#include <limits>

#include "algo/control/arm_models.hpp"
#include "arm_postures.hpp"
#include "unit_test.hpp"

namespace {

using Chain = wiper::KinematicChain<double, 7>;
using Vector = Chain::Vector;

const double kPi = 3.14159265358979323846;

const auto qa = wiper::test::posture_qa;
const auto qr = wiper::test::posture_qr;

struct Expected {
  double p[3];
  double r[9];
};

// The flange pose against the test vectors of control-kinematics-bus.md §2.3 (independently
// computed from the URDFs there), to the 6 digits they are printed with.
bool pose_matches(const Chain& chain, const Vector& q, const Expected& e) {
  const Chain::Transform t = chain.forward(q);
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(t(k, 3) - e.p[k]) > 2e-6) {
      return false;
    }
  }
  for (int k = 0; k < 9; ++k) {
    if (std::fabs(t(k / 3, k % 3) - e.r[k]) > 2e-6) {
      return false;
    }
  }
  return true;
}

const Expected kIdentityAt(double x, double z) {
  return {{x, 0.0, z}, {1, 0, 0, 0, 1, 0, 0, 0, 1}};
}

}  // namespace

TEST_GROUP(KinematicChain){};

TEST(KinematicChain, PandaMatchesItsTestVectors) {
  const Chain chain = Chain::create(wiper::arm_models::franka_panda<double>()).value();
  // At q = 0 the notes print R = I, but the α column sums to π about x, so the flange's z
  // points down: R = diag(1, −1, −1) (qa and qr below, which match, say the same).
  CHECK(pose_matches(chain, Vector::Zero(), {{0.088, 0.0, 0.926}, {1, 0, 0, 0, -1, 0, 0, 0, -1}}));
  CHECK(pose_matches(chain, qa(),
                     {{0.314057, 0.234254, 0.835124},
                      {0.501354, 0.843471, -0.192873, 0.848957, -0.436497, 0.297896, 0.167078,
                       -0.313093, -0.934911}}));
  CHECK(pose_matches(
      chain, qr(),
      {{0.306891, 0.0, 0.590282}, {0.707107, -0.707107, 0, -0.707107, -0.707107, 0, 0, 0, -1}}));
}

TEST(KinematicChain, Iiwa7MatchesItsTestVectors) {
  const Chain chain = Chain::create(wiper::arm_models::kuka_iiwa7<double>()).value();
  CHECK(pose_matches(chain, Vector::Zero(), kIdentityAt(0.0, 1.266)));
  CHECK(pose_matches(chain, qa(),
                     {{0.309025, 0.219398, 0.899480},
                      {-0.237926, -0.732095, 0.638301, -0.270373, 0.681118, 0.680424, -0.932893,
                       -0.010689, -0.359994}}));
  CHECK(pose_matches(
      chain, qr(),
      {{0.117157, 0.0, 0.496843}, {-0.707107, 0.707107, 0, 0.707107, 0.707107, 0, 0, 0, -1}}));
}

TEST(KinematicChain, Lwr4MatchesItsTestVectors) {
  const Chain chain = Chain::create(wiper::arm_models::kuka_lwr4<double>()).value();
  CHECK(pose_matches(chain, Vector::Zero(), kIdentityAt(0.0, 1.1785)));
  CHECK(pose_matches(chain, qa(),
                     {{-0.270695, -0.183197, 0.881940},
                      {-0.237926, -0.732095, -0.638301, -0.270373, 0.681118, -0.680424, 0.932893,
                       0.010689, -0.359994}}));
  CHECK(pose_matches(
      chain, qr(),
      {{-0.107157, 0.0, 0.515343}, {-0.707107, 0.707107, 0, 0.707107, 0.707107, 0, 0, 0, -1}}));
}

TEST(KinematicChain, TheJacobianIsTheCentralDifferenceOfTheForwardKinematics) {
  for (const auto& model :
       {wiper::arm_models::kuka_lwr4<double>(), wiper::arm_models::kuka_iiwa7<double>(),
        wiper::arm_models::franka_panda<double>()}) {
    const Chain chain = Chain::create(model).value();
    for (const Vector& q : {qa(), qr(), Vector(Vector::Constant(0.3))}) {
      Chain::Jacobian j;
      chain.jacobian(q, j);
      const double h = 1e-6;
      for (int i = 0; i < 7; ++i) {
        Vector plus = q;
        Vector minus = q;
        plus(i) += h;
        minus(i) -= h;
        const Chain::Transform tp = chain.forward(plus);
        const Chain::Transform tm = chain.forward(minus);
        const Eigen::Vector3d dp = (tp.block<3, 1>(0, 3) - tm.block<3, 1>(0, 3)) / (2 * h);
        // Rotation: vee(R(q+h)·R(q−h)ᵀ) / (2h) is the angular velocity for a unit joint rate.
        const Eigen::Matrix3d dr = tp.block<3, 3>(0, 0) * tm.block<3, 3>(0, 0).transpose();
        const Eigen::Vector3d w(dr(2, 1) - dr(1, 2), dr(0, 2) - dr(2, 0), dr(1, 0) - dr(0, 1));
        CHECK((j.block<3, 1>(0, i) - dp).norm() < 1e-8);
        CHECK((j.block<3, 1>(3, i) - w / (4 * h)).norm() < 1e-8);
      }
    }
  }
}

TEST(KinematicChain, FloatAgreesWithDoubleAndAFullTurnChangesNothing) {
  using ChainF = wiper::KinematicChain<float, 7>;
  const ChainF chain_f = ChainF::create(wiper::arm_models::kuka_lwr4<float>()).value();
  const Chain chain = Chain::create(wiper::arm_models::kuka_lwr4<double>()).value();
  const Chain::Transform t = chain.forward(qa());
  const ChainF::Transform tf = chain_f.forward(qa().cast<float>());
  CHECK((tf.cast<double>() - t).cwiseAbs().maxCoeff() < 2e-6);
  Vector turned = qa();
  turned(3) += 2 * kPi;
  CHECK((chain.forward(turned) - t).cwiseAbs().maxCoeff() < 1e-12);
}

TEST(KinematicChain, BadModelsAreRefused) {
  auto model = wiper::arm_models::kuka_lwr4<double>();
  model.rows[2].d = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, Chain::create(model).status());
  model = wiper::arm_models::kuka_lwr4<double>();
  model.position_min_rad[1] = model.position_max_rad[1];
  CHECK_EQUAL(wiper::Status::out_of_range, Chain::create(model).status());
  model = wiper::arm_models::kuka_lwr4<double>();
  model.torque_max_nm[6] = 0.0;
  CHECK_EQUAL(wiper::Status::out_of_range, Chain::create(model).status());
}
