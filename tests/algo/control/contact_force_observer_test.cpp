#include "algo/control/contact_force_observer.hpp"

#include <cmath>
#include <limits>

#include "algo/control/arm_models.hpp"
#include "algo/control/cartesian_impedance.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Observer = wiper::ContactForceObserver<double, 7>;
using Controller = wiper::CartesianImpedanceController<double, 7>;
using Vector = Observer::Vector;
using V3 = Eigen::Vector3d;
using wiper::Status;

wiper::TableFrame<double> table() {
  return wiper::TableFrame<double>::create(V3(0.55, 0.0, 0.10), V3::UnitZ(), V3::UnitX()).value();
}

Controller::MassMatrix test_mass() {
  Controller::MassMatrix m = Controller::MassMatrix::Identity() * 0.3;
  m.diagonal() << 3.0, 3.0, 1.2, 1.0, 0.3, 0.2, 0.05;
  m(0, 1) = m(1, 0) = 0.4;
  m(1, 3) = m(3, 1) = 0.3;
  return m;
}

#if defined(WIPER_TARGET_TESTS)
constexpr int kPostures = 10;  // the m7 (in QEMU): the host takes 50
#else
constexpr int kPostures = 50;
#endif

}  // namespace

TEST_GROUP(ContactForceObserver){};

TEST(ContactForceObserver, TheDesignsRowsTakeAToolForceBackToItsNormalPart) {
  // Any force and moment at the tool reach the joints as Jᵀ·F; the row gives back n·f alone
  // (within the μ² regularisation's bias), at wiping postures around the table.
  const auto chain =
      wiper::KinematicChain<double, 7>::create(wiper::arm_models::kuka_lwr4<double>()).value();
  const Controller controller = Controller::create(chain, table(), {}).value();
  wiper::test::Xorshift32 random{7};
  for (int k = 0; k < kPostures; ++k) {
    Vector q;
    q << 0.0, 0.6, 0.0, -1.4, 0.0, 0.9, 0.0;
    for (int i = 0; i < 7; ++i) {
      q(i) += 0.3 * (random.unit() - 0.5);
    }
    wiper::TaskDamping<double, 7> design;
    CHECK(controller.design_damping(q, test_mass(), controller.parameters().execute, design) ==
          Status::ok);
    Controller::Jacobian jacobian;
    V3 position;
    Eigen::Matrix3d rotation;
    controller.tool_kinematics(q, jacobian, position, rotation);
    Eigen::Matrix<double, 6, 1> wrench;
    for (int i = 0; i < 6; ++i) {
      wrench(i) = 20.0 * (random.unit() - 0.5);
    }
    const double normal = table().normal().dot(wrench.head<3>());
    DOUBLES_EQUAL(normal, design.contact.force.dot(jacobian.transpose() * wrench),
                  2e-3 * wrench.norm());
    CHECK((design.contact.inertia - test_mass() * design.contact.force).norm() < 1e-9);
  }
}

TEST(ContactForceObserver, AcceleratingFreeOfContactReadsZeroAndAStepIsFilteredByT) {
  // Synthetic rows and M: the joints swing (q̇ = A·sin ωt) with the sensors reading exactly
  // M·q̈ + bias (the backward difference of q̇, as the observer sees it): nothing external.
  // Then a contact force of 12 N appears: F̂ rises as 1 − (1 − dt/T)^k.
  Observer observer = Observer::create(0.005, 0.001).value();
  const Controller::MassMatrix mass = test_mass();
  Observer::Rows rows;
  rows.force << 0.5, -1.2, 0.3, 2.0, -0.4, 0.8, 0.1;
  rows.inertia = mass * rows.force;
  Vector amplitude;
  amplitude << 0.4, 0.6, -0.3, 0.8, 0.5, -0.7, 1.0;
  Vector bias;
  bias << 3.0, -40.0, 2.0, 15.0, -1.0, 2.0, 0.1;
  // τ_ext with r·τ_ext = 12 N.
  const Vector external = rows.force * (12.0 / rows.force.squaredNorm());
  Vector previous = Vector::Zero();
  double worst_free = 0.0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 0.001;
    const Vector qd = amplitude * std::sin(8.0 * t);
    const Vector qdd = (qd - previous) / 0.001;
    const bool touching = k > 2000;
    const Vector sensed = mass * qdd + bias - (touching ? external : Vector::Zero());
    const double estimate = observer.update(rows, qd, bias, sensed);
    if (k > 0 && !touching) {
      worst_free = std::fmax(worst_free, std::fabs(estimate));
    }
    if (touching) {
      const double expected = 12.0 * (1.0 - std::pow(1.0 - 0.2, k - 2000));
      DOUBLES_EQUAL(expected, estimate, 1e-6);
    }
    previous = qd;
  }
  CHECK(worst_free < 1e-6);
  // restart() forgets: the next update starts on its own measurement.
  observer.restart();
  DOUBLES_EQUAL(12.0, observer.update(rows, Vector::Zero(), bias, bias - external), 1e-9);
}

TEST(ContactForceObserver, BadFilterParametersAreRefused) {
  CHECK_EQUAL(Status::out_of_range, Observer::create(0.0005, 0.001).status());  // T < dt
  CHECK_EQUAL(Status::out_of_range, Observer::create(0.005, 0.0).status());
  CHECK_EQUAL(Status::non_finite_input,
              Observer::create(std::numeric_limits<double>::quiet_NaN(), 0.001).status());
  CHECK(Observer::create(0.001, 0.001).ok());
}
