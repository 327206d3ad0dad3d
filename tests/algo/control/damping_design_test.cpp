#include "algo/control/damping_design.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Design = wiper::DampingDesign<double, 6>;
using M6 = Design::Matrix;

M6 random_spd(wiper::test::Xorshift32& random, double floor) {
  M6 a;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      a(i, j) = random.signed_unit();
    }
  }
  M6 spd = a * a.transpose();
  spd.diagonal().array() += floor;
  return spd;
}

}  // namespace

TEST_GROUP(DampingDesign){};

TEST(DampingDesign, AUnitMassAxisGetsTwoXiRootK) {
  // Λ = m·I, K diagonal: each axis is a mass-spring, critical-ratio damping 2ξ√(k·m).
  M6 k = M6::Zero();
  k.diagonal() << 2000, 2000, 0, 150, 150, 150;
  const M6 inertia = M6::Identity() * 4.0;
  M6 d;
  CHECK_EQUAL(wiper::Status::ok, Design::design(k, inertia, 0.7, d));
  for (int i = 0; i < 6; ++i) {
    DOUBLES_EQUAL(2.0 * 0.7 * std::sqrt(k(i, i) * 4.0), d(i, i), 1e-9);
  }
  DOUBLES_EQUAL(0.0, (d - M6(d.diagonal().asDiagonal())).norm(), 1e-9);
}

TEST(DampingDesign, EveryGeneralisedModeIsDampedAtTheRatio) {
  // Independent property: for K·v = λ·Λ·v, D·v = 2ξ√λ·Λ·v.
  auto random = wiper::test::Xorshift32::from_seed(99);
  for (int trial = 0; trial < 20; ++trial) {
    const M6 inertia = random_spd(random, 0.5);
    M6 k = random_spd(random, 0.0) * 100.0;
    M6 d;
    CHECK_EQUAL(wiper::Status::ok, Design::design(k, inertia, 0.9, d));
    const Eigen::GeneralizedSelfAdjointEigenSolver<M6> modes(k, inertia);
    for (int i = 0; i < 6; ++i) {
      const Eigen::Matrix<double, 6, 1> v = modes.eigenvectors().col(i);
      const double lambda = modes.eigenvalues()(i);
      const Eigen::Matrix<double, 6, 1> expected = 2.0 * 0.9 * std::sqrt(lambda) * (inertia * v);
      CHECK((d * v - expected).norm() < 1e-8 * (1.0 + expected.norm()));
    }
    CHECK((d - d.transpose()).norm() < 1e-9);
  }
}

TEST(DampingDesign, BadInputIsRefusedAndTheOutputUntouched) {
  M6 d = M6::Constant(3.0);
  M6 k = M6::Identity();
  CHECK_EQUAL(wiper::Status::degenerate_input, Design::design(k, M6::Zero(), 0.7, d));
  CHECK_EQUAL(wiper::Status::out_of_range, Design::design(k, M6::Identity(), -0.1, d));
  k(2, 3) = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, Design::design(k, M6::Identity(), 0.7, d));
  CHECK(d == M6::Constant(3.0));
  // A slightly indefinite K (interpolation) gives zero damping in that mode, never NaN.
  M6 indefinite = M6::Identity() * 100.0;
  indefinite(4, 4) = -1e-9;
  CHECK_EQUAL(wiper::Status::ok, Design::design(indefinite, M6::Identity(), 0.7, d));
  CHECK(d.allFinite());
  DOUBLES_EQUAL(0.0, d(4, 4), 1e-12);
}
