#include "algo/control/cartesian_impedance.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "algo/control/arm_models.hpp"
#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Chain = wiper::KinematicChain<double, 7>;
using Controller = wiper::CartesianImpedanceController<double, 7>;
using Vector = Controller::Vector;
using V3 = Controller::Vector3;
using Mass = Controller::MassMatrix;
using wiper::ImpedanceMode;
using wiper::Status;

#if defined(WIPER_TARGET_TESTS)
constexpr int kRandomStates = 2000;  // the m7 (in QEMU): the host runs 10⁵
#else
constexpr int kRandomStates = 100000;
#endif

Chain lwr4() {
  return Chain::create(wiper::arm_models::kuka_lwr4<double>()).value();
}

wiper::TableFrame<double> table() {
  return wiper::TableFrame<double>::create(V3(0.55, 0.0, 0.10), V3::UnitZ(), V3::UnitX()).value();
}

// A wiping posture of the LWR4 over the table (elbow up, flange down).
Vector wiping_posture() {
  Vector q;
  q << 0.0, 0.6, 0.0, -1.4, 0.0, 0.9, 0.0;
  return q;
}

// A plausible, well-conditioned mass matrix (the controller only needs one SPD M).
Mass test_mass() {
  Mass m = Mass::Identity() * 0.3;
  m.diagonal() << 3.0, 3.0, 1.2, 1.0, 0.3, 0.2, 0.05;
  m(0, 1) = m(1, 0) = 0.4;
  m(1, 3) = m(3, 1) = 0.3;
  return m;
}

// Λ = (J·M⁻¹·Jᵀ + λ²I)⁻¹ for test_mass(), by an explicit inverse (the law factors it).
Eigen::Matrix<double, 6, 6> damped_task_inertia(const Controller::Jacobian& jacobian,
                                                const wiper::ImpedanceParameters<double>& p) {
  const double lambda = p.pseudo_inverse_damping;
  return (jacobian * test_mass().inverse() * jacobian.transpose() +
          lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity())
      .inverse();
}

Controller make(const wiper::ImpedanceParameters<double>& parameters = {}) {
  return Controller::create(lwr4(), table(), parameters).value();
}

double random_in(wiper::test::Xorshift32& random, double low, double high) {
  return low + (high - low) * random.unit();
}

Vector random_configuration(wiper::test::Xorshift32& random) {
  const auto model = wiper::arm_models::kuka_lwr4<double>();
  Vector q;
  for (int i = 0; i < 7; ++i) {
    const auto k = static_cast<std::size_t>(i);
    q(i) = random_in(random, model.position_min_rad[k] - 0.1, model.position_max_rad[k] + 0.1);
  }
  if (random.below(4) == 0) {  // a quarter at or near the stretched, singular pose
    q(1) = 1e-4 * random.signed_unit();
    q(3) = 1e-4 * random.signed_unit();
    q(5) = 1e-4 * random.signed_unit();
  }
  return q;
}

Eigen::Quaterniond random_quaternion(wiper::test::Xorshift32& random) {
  Eigen::Quaterniond q(random.signed_unit(), random.signed_unit(), random.signed_unit(),
                       random.signed_unit());
  q.normalize();
  return q;
}

}  // namespace

TEST_GROUP(CartesianImpedance){};

TEST(CartesianImpedance, RandomStatesKeepEveryTorqueAndStepWithinItsLimit) {
  auto random = wiper::test::Xorshift32::from_seed(2024);
  Controller controller = make();
  const auto model = wiper::arm_models::kuka_lwr4<double>();
  CHECK_EQUAL(Status::ok, controller.start(wiping_posture(), test_mass(), Vector::Zero(),
                                           ImpedanceMode::execute));
  Vector previous = Vector::Zero();
  int singular_seen = 0;
  for (int n = 0; n < kRandomStates; ++n) {
    const Vector q = random_configuration(random);
    Vector qd;
    Vector gravity;
    for (int i = 0; i < 7; ++i) {
      qd(i) = 3.0 * random.signed_unit();
      gravity(i) = 80.0 * random.signed_unit();
    }
    if (random.below(50) == 0) {
      (void)controller.set_mode(static_cast<ImpedanceMode>(random.below(3)));
    }
    wiper::CartesianTarget<double> target;
    target.position =
        V3(random_in(random, -1, 1), random_in(random, -1, 1), random_in(random, 0, 1));
    target.velocity = V3(random.signed_unit(), random.signed_unit(), random.signed_unit());
    target.orientation = random_quaternion(random);
    (void)controller.set_target(target);  // refused in HOLD, which is part of the test
    if (random.below(10) == 0) {
      CHECK_EQUAL(Status::ok, controller.design_damping(q, test_mass()));
    }
    const auto out = controller.step(q, qd, gravity);
    CHECK_EQUAL(Status::ok, out.status());
    singular_seen += std::fabs(q(3)) < 1e-3 ? 1 : 0;
    for (int i = 0; i < 7; ++i) {
      const double tau = out->torque(i);
      CHECK(std::isfinite(tau));
      CHECK(std::fabs(tau) <= model.torque_max_nm[static_cast<std::size_t>(i)] + 1e-12);
      CHECK(std::fabs(tau - previous(i)) <= 1.0 + 1e-12);
    }
    previous = out->torque;
  }
  CHECK(singular_seen > kRandomStates / 8);
}

TEST(CartesianImpedance, AStaticOffsetGivesTheSpringForceThroughTheJacobianTranspose) {
  // Eq.: τ = Jᵀ·K·e + g when q̇ = 0, q = the posture, nothing clipped. The reference is built
  // here from the chain's Jacobian and the tool offset, independently of the controller.
  wiper::ImpedanceParameters<double> p;
  p.torque_step_max_nm = 1e6;  // no ramp: compare the law itself
  Controller controller = make(p);
  const Vector q = wiping_posture();
  CHECK_EQUAL(Status::ok, controller.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  auto target = controller.pose_of(q);
  const V3 offset(0.01, -0.02, 0.0);
  target.position += offset;
  CHECK_EQUAL(Status::ok, controller.set_target(target));
  Vector gravity;
  gravity << 0.0, 30.0, 1.0, -12.0, 0.5, 2.0, 0.0;
  const auto out = controller.step(q, Vector::Zero(), gravity);
  CHECK_EQUAL(Status::ok, out.status());

  Chain::Jacobian j;
  lwr4().jacobian(q, j);
  const Chain::Transform t = lwr4().forward(q);
  const V3 r = t.block<3, 1>(0, 2) * p.tool_length_m;
  Eigen::Matrix<double, 3, 7> jv = j.topRows<3>();
  for (int i = 0; i < 7; ++i) {
    jv.col(i) += j.block<3, 1>(3, i).cross(r);
  }
  // In EXECUTE: 2000 N/m in the plane, nothing along the normal, 10 N pressing down.
  const V3 force(2000.0 * offset.x(), 2000.0 * offset.y(), -10.0);
  const Vector expected = jv.transpose() * force + gravity;
  for (int i = 0; i < 7; ++i) {
    DOUBLES_EQUAL(expected(i), out->torque(i), 1e-9);
  }
  DOUBLES_EQUAL(10.0, out->normal_force_n, 1e-12);
}

TEST(CartesianImpedance, TheToolJacobianMatchesFiniteDifferencesOfTheToolPoint) {
  Controller controller = make();
  const Vector q = wiping_posture();
  Controller::Jacobian j;
  V3 p;
  Eigen::Matrix3d r;
  controller.tool_kinematics(q, j, p, r);
  const double h = 1e-6;
  for (int i = 0; i < 7; ++i) {
    Vector plus = q;
    Vector minus = q;
    plus(i) += h;
    minus(i) -= h;
    const V3 numeric =
        (controller.pose_of(plus).position - controller.pose_of(minus).position) / (2 * h);
    CHECK((numeric - j.block<3, 1>(0, i)).norm() < 1e-8);
  }
}

TEST(CartesianImpedance, TheQuaternionSignOfTheTargetDoesNotMatter) {
  Controller a = make();
  Controller b = make();
  auto random = wiper::test::Xorshift32::from_seed(7);
  const Vector q = wiping_posture();
  CHECK_EQUAL(Status::ok, a.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  CHECK_EQUAL(Status::ok, b.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  for (int n = 0; n < 200; ++n) {
    wiper::CartesianTarget<double> target = a.pose_of(q);
    const Eigen::Quaterniond tilt(Eigen::AngleAxisd(0.2 * random.signed_unit(), V3::UnitX()));
    target.orientation = tilt * target.orientation;
    wiper::CartesianTarget<double> flipped = target;
    flipped.orientation.coeffs() = -target.orientation.coeffs();
    CHECK_EQUAL(Status::ok, a.set_target(target));
    CHECK_EQUAL(Status::ok, b.set_target(flipped));
    Vector qd;
    for (int i = 0; i < 7; ++i) {
      qd(i) = 0.5 * random.signed_unit();
    }
    const auto ta = a.step(q, qd, Vector::Zero());
    const auto tb = b.step(q, qd, Vector::Zero());
    CHECK((ta->torque - tb->torque).norm() < 1e-12);
  }
}

TEST(CartesianImpedance, ASingularPoseGivesAFiniteTorque) {
  Controller controller = make();
  const Vector stretched = Vector::Zero();  // the LWR4 upright: shoulder, elbow and wrist aligned
  CHECK_EQUAL(Status::ok,
              controller.start(stretched, test_mass(), Vector::Zero(), ImpedanceMode::hold));
  CHECK_EQUAL(Status::ok, controller.set_mode(ImpedanceMode::teach));
  auto target = controller.pose_of(stretched);
  target.position.x() += 0.3;  // far away: clipped
  CHECK_EQUAL(Status::ok, controller.set_target(target));
  const auto out = controller.step(stretched, Vector::Constant(0.1), Vector::Zero());
  CHECK_EQUAL(Status::ok, out.status());
  CHECK(out->torque.allFinite());
  CHECK(out->position_error_clipped);
}

TEST(CartesianImpedance, AModeSwitchFiltersTheGainsAndNeverStepsTheTorque) {
  Controller controller = make();
  const Vector q = wiping_posture();
  CHECK_EQUAL(Status::ok, controller.start(q, test_mass(), Vector::Zero(), ImpedanceMode::teach));
  auto target = controller.pose_of(q);
  target.position += V3(0.03, 0.03, 0.0);  // a 4 cm offset the teach mode ignores
  CHECK_EQUAL(Status::ok, controller.set_target(target));
  CHECK_EQUAL(Status::ok, controller.set_mode(ImpedanceMode::execute));
  Vector previous = Vector::Zero();
  double largest_step = 0.0;
  for (int n = 0; n < 3000; ++n) {
    const auto out = controller.step(q, Vector::Zero(), Vector::Zero());
    CHECK_EQUAL(Status::ok, out.status());
    largest_step = std::fmax(largest_step, (out->torque - previous).cwiseAbs().maxCoeff());
    previous = out->torque;
    if (n == 0) {
      // One cycle takes 0.5 % of the way (franka_ros's filter).
      DOUBLES_EQUAL(0.005 * 2000.0, controller.gains().stiffness_n_m.x(), 1e-9);
    }
  }
  CHECK(largest_step <= 1.0 + 1e-12);
  DOUBLES_EQUAL(2000.0, controller.gains().stiffness_n_m.x(), 1.0);
  DOUBLES_EQUAL(10.0, controller.gains().normal_force_n, 0.01);
}

// The law started at the wiping posture in `mode` with no Cartesian spring (the teach gains,
// no rotational stiffness, also for EXECUTE: no pressing force), then held at rest at q for 200
// ticks while its torque ramps in: what is left is the posture torque K_n·(start − q),
// projected. The Jacobian at q.
struct PostureTorque {
  wiper::ImpedanceParameters<double> parameters;
  Vector start;
  Vector q;
  Vector torque;
  Controller::Jacobian jacobian;
};
PostureTorque posture_torque_at_rest(ImpedanceMode mode) {
  PostureTorque result;
  result.parameters.teach.rotational_stiffness_nm_rad = 0.0;
  result.parameters.teach.rotational_damping_floor_nm_s_rad = 1.0;  // a compliant axis needs one
  result.parameters.execute = result.parameters.teach;
  Controller controller = make(result.parameters);
  result.start = wiping_posture();
  CHECK_EQUAL(Status::ok, controller.start(result.start, test_mass(), Vector::Zero(), mode));
  result.q = result.start;
  result.q << 0.08, 0.55, -0.1, -1.3, 0.12, 0.95, -0.05;
  CHECK_EQUAL(Status::ok, controller.design_damping(result.q, test_mass()));
  for (int n = 0; n < 201; ++n) {  // the torque ramps at 1 N·m a cycle
    const wiper::Result<Controller::Output> out =
        controller.step(result.q, Vector::Zero(), Vector::Zero());
    CHECK_EQUAL(Status::ok, out.status());
    result.torque = out->torque;
  }
  V3 position;
  Eigen::Matrix3d rotation;
  controller.tool_kinematics(result.q, result.jacobian, position, rotation);
  return result;
}

TEST(CartesianImpedance, ThePostureTorqueIsProjectedIntoTheNullSpaceOfTheDesignsJacobian) {
  // No Cartesian spring (teach, no rotational stiffness) and the arm at rest: the torque is the
  // posture torque τ₀ = K_n·(q_start − q) through N = I − Jᵀ(J·Jᵀ + λ²I)⁻¹J, N's weight from
  // the damping designed at q (HOLD and TEACH: the hand feels the arm as it always has). Expected:
  // N from J's SVD, V·diag(λ²/(σ² + λ²))·Vᵀ plus the directions J does not see.
  const auto& [parameters, start, q, torque, jacobian] =
      posture_torque_at_rest(ImpedanceMode::teach);
  const Eigen::JacobiSVD<Eigen::Matrix<double, 7, 6>> svd(jacobian.transpose(),
                                                          Eigen::ComputeFullU);
  const double lambda = parameters.pseudo_inverse_damping;
  Eigen::Matrix<double, 7, 7> projector = Eigen::Matrix<double, 7, 7>::Identity();
  for (int k = 0; k < 6; ++k) {
    const double s = svd.singularValues()(k);
    projector -= (s * s / (s * s + lambda * lambda)) * svd.matrixU().col(k) *
                 svd.matrixU().col(k).transpose();
  }
  const Vector expected = projector * (parameters.nullspace_stiffness_nm_rad * (start - q));
  CHECK(expected.norm() > 0.1);  // a torque worth checking, below the 5 N·m cap
  CHECK(expected.cwiseAbs().maxCoeff() < parameters.nullspace_torque_max_nm);
  CHECK((torque - expected).cwiseAbs().maxCoeff() < 1e-9);
  // The task barely feels it: J·N·τ₀ = λ²(J·Jᵀ + λ²I)⁻¹·J·τ₀.
  CHECK((jacobian * torque).norm() < 0.05 * (jacobian * (start - q) * 10.0).norm());
}

TEST(CartesianImpedance, InExecuteThePostureTorqueIsProjectedSoThatTheToolIsNotAccelerated) {
  // EXECUTE with no Cartesian spring and no pressing force and the arm at rest: the torque is
  // the posture torque τ₀ = K_n·(q_start − q) through the dynamically consistent N = I −
  // Jᵀ·Λ·J·M⁻¹, Λ = (J·M⁻¹·Jᵀ + λ²I)⁻¹ from the damping designed at q (Khatib). Expected: N formed
  // here by explicit inverses; and the tool point's acceleration under it, J·M⁻¹·N·τ₀, is what λ
  // leaves of J·M⁻¹·τ₀ (a posture torque through the kinematic projector I − Jᵀ(J·Jᵀ)⁻¹J
  // accelerates the tool, and a table under it feels that as force).
  const auto& [parameters, start, q, torque, jacobian] =
      posture_torque_at_rest(ImpedanceMode::execute);
  const Mass mass_inverse = test_mass().inverse();
  const Eigen::Matrix<double, 6, 6> task_inertia = damped_task_inertia(jacobian, parameters);
  const Eigen::Matrix<double, 7, 7> projector =
      Eigen::Matrix<double, 7, 7>::Identity() -
      jacobian.transpose() * task_inertia * jacobian * mass_inverse;
  const Vector posture = parameters.nullspace_stiffness_nm_rad * (start - q);
  const Vector expected = projector * posture;
  CHECK(expected.norm() > 0.1);  // a torque worth checking, below the 5 N·m cap
  CHECK(expected.cwiseAbs().maxCoeff() < parameters.nullspace_torque_max_nm);
  CHECK((torque - expected).cwiseAbs().maxCoeff() < 1e-9);
  const double unprojected = (jacobian * mass_inverse * posture).norm();
  CHECK((jacobian * mass_inverse * torque).norm() < 0.05 * unprojected);
  const Eigen::Matrix<double, 7, 7> kinematic =
      Eigen::Matrix<double, 7, 7>::Identity() -
      jacobian.transpose() * (jacobian * jacobian.transpose()).inverse() * jacobian;
  CHECK((jacobian * mass_inverse * kinematic * posture).norm() > 0.1 * unprojected);
}

TEST(CartesianImpedance, TheToolPointsBiasAccelerationIsFedForwardThroughTheTaskInertia) {
  // Two laws in the same state, at q₁ with the joints moving at q̇; one came from q₀ = q₁ − q̇·dt
  // a tick before, the other stood at q₁. They differ by Jᵀ·Λ·(−J̇·q̇) alone: the acceleration
  // the moving joints give the tool point with q̈ = 0, which the joint-space c(q, q̇) does not
  // cover (EXECUTE: in TEACH the hand moves the arm). J̇·q̇ checked against the tool point's
  // second difference along q₀ + q̇·t.
  wiper::ImpedanceParameters<double> parameters;
  parameters.torque_step_max_nm = 1e6;  // no ramp: the torques as the law asks them
  Controller moving = make(parameters);
  Controller standing = make(parameters);
  const Vector q1 = wiping_posture();
  Vector qd;
  qd << 0.3, -0.2, 0.25, 0.4, -0.3, 0.35, 0.2;
  const double dt = parameters.control_period_s;
  const Vector q0 = q1 - qd * dt;
  for (Controller* c : {&moving, &standing}) {
    CHECK_EQUAL(Status::ok, c->start(q1, test_mass(), Vector::Zero(), ImpedanceMode::execute));
    CHECK_EQUAL(Status::ok, c->design_damping(q1, test_mass()));
  }
  CHECK(moving.step(q0, qd, Vector::Zero()).ok());
  CHECK(standing.step(q1, qd, Vector::Zero()).ok());
  const auto a = moving.step(q1, qd, Vector::Zero());
  const auto b = standing.step(q1, qd, Vector::Zero());
  Controller::Jacobian j0;
  Controller::Jacobian j1;
  V3 p;
  Eigen::Matrix3d r;
  moving.tool_kinematics(q0, j0, p, r);
  moving.tool_kinematics(q1, j1, p, r);
  const Eigen::Matrix<double, 6, 1> bias_acceleration = (j1 - j0) * qd / dt;
  // The tool point's own acceleration along q(t) = q₁ + q̇·t (q̈ = 0), by finite differences.
  const double h = 1e-4;
  V3 ahead;
  V3 here;
  V3 behind;
  moving.tool_kinematics(q1 + qd * h, j0, ahead, r);
  moving.tool_kinematics(q1, j0, here, r);
  moving.tool_kinematics(q1 - qd * h, j0, behind, r);
  const V3 measured = (ahead - 2.0 * here + behind) / (h * h);
  CHECK(measured.norm() > 0.05);  // worth feeding forward
  CHECK((bias_acceleration.head<3>() - measured).norm() < 0.02 * measured.norm());
  const Eigen::Matrix<double, 6, 6> task_inertia = damped_task_inertia(j1, parameters);
  const Vector expected = -j1.transpose() * task_inertia * bias_acceleration;
  CHECK(expected.norm() > 0.01);
  CHECK((a->torque - b->torque - expected).cwiseAbs().maxCoeff() < 1e-6 * expected.norm() + 1e-9);
}

TEST(CartesianImpedance, HoldKeepsTheLastMeasuredPoseAndRefusesTargets) {
  Controller controller = make();
  const Vector q = wiping_posture();
  CHECK_EQUAL(Status::ok, controller.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  CHECK_EQUAL(Status::ok, controller.step(q, Vector::Zero(), Vector::Zero()).status());
  CHECK_EQUAL(Status::ok, controller.set_mode(ImpedanceMode::hold));
  CHECK((controller.target().position - controller.pose_of(q).position).norm() < 1e-12);
  CHECK_EQUAL(Status::invalid_state, controller.set_target(controller.pose_of(q)));
}

TEST(CartesianImpedance, HoldWithAnOffsetHoldsTheLastPoseMovedByItAndANaNOffsetChangesNothing) {
  Controller controller = make();
  const Vector q = wiping_posture();
  CHECK_EQUAL(Status::ok, controller.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  CHECK_EQUAL(Status::ok, controller.step(q, Vector::Zero(), Vector::Zero()).status());
  const V3 lift = table().normal() * 0.02;
  CHECK_EQUAL(Status::non_finite_input,
              controller.set_mode(ImpedanceMode::hold, V3(0.0, std::nan(""), 0.0)));
  CHECK(controller.mode() == ImpedanceMode::execute);
  CHECK_EQUAL(Status::ok, controller.set_mode(ImpedanceMode::hold, lift));
  CHECK((controller.target().position - (controller.pose_of(q).position + lift)).norm() < 1e-12);
  // 2 cm above the table's plane from where the tool was: along its normal, nowhere else.
  const V3 moved = controller.target().position - controller.pose_of(q).position;
  DOUBLES_EQUAL(0.02, table().normal().dot(moved), 1e-12);
  DOUBLES_EQUAL(0.0, table().u().dot(moved), 1e-12);
  DOUBLES_EQUAL(0.0, table().v().dot(moved), 1e-12);
}

// A controller started in EXECUTE at the wiping posture, and the tool's Jacobian and position
// there.
struct Executing {
  Controller controller = make();
  Vector q = wiping_posture();
  Controller::Jacobian j;
  V3 position;
  Executing() {
    CHECK_EQUAL(Status::ok,
                controller.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
    Eigen::Matrix3d r;
    controller.tool_kinematics(q, j, position, r);
  }
};

TEST(CartesianImpedance, TheNormalForceFadesWithApproachSpeedAndTurnsBelowTheTable) {
  const wiper::ImpedanceParameters<double> p;
  Executing executing;
  Controller& controller = executing.controller;
  const Vector& q = executing.q;
  const Controller::Jacobian& j = executing.j;
  const V3& position = executing.position;
  // Joint velocities that move the tool straight down at a given speed (least squares).
  auto downward = [&](double speed) {
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    twist(2) = -speed;
    return Vector(j.transpose() * (j * j.transpose()).ldlt().solve(twist));
  };
  const double table_height = position.z() - 0.10;  // the table frame's origin is at z = 0.10
  CHECK(std::fabs(table_height) < 0.5);
  const double soft = p.normal_speed_soft_m_s;
  const double guard = p.normal_speed_guard_m_s;
  const auto slow = controller.step(q, downward(0.5 * soft), Vector::Zero());
  DOUBLES_EQUAL(10.0, slow->normal_force_n, 1e-9);
  CHECK_FALSE(slow->normal_guard_active);
  const auto halfway = controller.step(q, downward(0.5 * (soft + guard)), Vector::Zero());
  DOUBLES_EQUAL(5.0, halfway->normal_force_n, 1e-6);
  CHECK(halfway->normal_guard_active);
  const auto fast = controller.step(q, downward(1.5 * guard), Vector::Zero());
  DOUBLES_EQUAL(0.0, fast->normal_force_n, 1e-12);
}

TEST(CartesianImpedance, TheToolLandsSlowerAndIsDampedMoreOnTheTable) {
  // Over the last landing_height_m the guard's speeds fall linearly to landing_speed_fraction
  // of theirs: at half that height over the table the force is half faded at 0.7 of the speed
  // that halves it higher up. On the table (the estimate at the set-point) the normal damping
  // rises by contact_damping_n_s_m — the torque of a law without it differs by Jᵀ of that
  // force along n — and normal_force_n reports the pressing force alone.
  wiper::ImpedanceParameters<double> p;
  p.torque_step_max_nm = 1e6;  // no ramp: the torques as the law asks them
  const Vector q = wiping_posture();
  Controller::Jacobian j;
  V3 position;
  Eigen::Matrix3d r;
  make(p).tool_kinematics(q, j, position, r);
  const V3 origin = position - V3::UnitZ() * (0.5 * p.landing_height_m);
  const wiper::TableFrame<double> near =
      wiper::TableFrame<double>::create(origin, V3::UnitZ(), V3::UnitX()).value();
  wiper::ImpedanceParameters<double> undamped = p;
  undamped.contact_damping_n_s_m = 0.0;
  Controller landing = Controller::create(lwr4(), near, p).value();
  Controller plain = Controller::create(lwr4(), near, undamped).value();
  auto downward = [&](double speed) {
    Eigen::Matrix<double, 6, 1> twist = Eigen::Matrix<double, 6, 1>::Zero();
    twist(2) = -speed;
    return Vector(j.transpose() * (j * j.transpose()).ldlt().solve(twist));
  };
  const double scale = p.landing_speed_fraction + (1.0 - p.landing_speed_fraction) * 0.5;
  const double halving = 0.5 * (p.normal_speed_soft_m_s + p.normal_speed_guard_m_s);
  for (Controller* c : {&landing, &plain}) {
    CHECK_EQUAL(Status::ok, c->start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  }
  const auto in_the_air = landing.step(q, downward(halving * scale), Vector::Zero());
  DOUBLES_EQUAL(5.0, in_the_air->normal_force_n, 1e-6);
  CHECK_FALSE(in_the_air->force_loop.in_contact);
  // Pressed with the set-point (the sensors read Jᵀ of 10 N along n less), moving down slowly.
  const Vector bias = Vector::Constant(1.0);
  const Vector sensed = bias - j.topRows<3>().transpose() * (10.0 * V3::UnitZ());
  const double speed = 0.01;
  Vector torque[2];
  for (int k = 0; k < 2; ++k) {
    Controller& c = k == 0 ? landing : plain;
    CHECK(c.observe_contact(Vector::Zero(), bias, sensed).ok());
    const auto pressed = c.step(q, downward(speed), bias);
    CHECK(pressed->force_loop.in_contact);
    DOUBLES_EQUAL(10.0, pressed->normal_force_n, 0.1);
    torque[k] = pressed->torque;
  }
  const Vector expected =
      j.topRows<3>().transpose() * (V3::UnitZ() * (p.contact_damping_n_s_m * speed));
  CHECK(expected.norm() > 0.1);
  CHECK((torque[0] - torque[1] - expected).cwiseAbs().maxCoeff() < 1e-6);
}

TEST(CartesianImpedance, InExecuteTheObservedContactForceIsRegulatedToTheSetPoint) {
  // The sensors read the bias less Jᵀ of an 8.5 N push along n (at rest): the observer sees
  // 8.5 N, and the next step presses 10 + k_P·1.5 + k_I·1.5·dt.
  const wiper::ImpedanceParameters<double> p;
  Executing arm;
  const Vector bias = Vector::Constant(1.0);
  const Vector sensed = bias - arm.j.topRows<3>().transpose() * (8.5 * table().normal());
  const auto felt = arm.controller.observe_contact(Vector::Zero(), bias, sensed);
  CHECK(felt.ok());
  DOUBLES_EQUAL(8.5, *felt, 0.02);
  const auto pressed = arm.controller.step(arm.q, Vector::Zero(), bias);
  const double error = 10.0 - *felt;
  DOUBLES_EQUAL(10.0 + p.force_loop.proportional * error +
                    p.force_loop.integral_per_s * error * p.control_period_s,
                pressed->normal_force_n, 1e-9);
  CHECK(pressed->force_loop.in_contact);
  DOUBLES_EQUAL(*felt, pressed->estimated_normal_force_n, 0.0);
  // Non-finite sensors are refused and the estimate stands.
  CHECK_EQUAL(Status::non_finite_input,
              arm.controller
                  .observe_contact(Vector::Zero(), bias,
                                   Vector::Constant(std::numeric_limits<double>::quiet_NaN()))
                  .status());
  DOUBLES_EQUAL(*felt, arm.controller.step(arm.q, Vector::Zero(), bias)->estimated_normal_force_n,
                0.0);
}

TEST(CartesianImpedance, JointsNearALimitArePushedBack) {
  wiper::ImpedanceParameters<double> p;
  p.torque_step_max_nm = 1e6;
  Controller near = make(p);
  Controller free = make(p);
  Vector q = wiping_posture();
  const auto model = wiper::arm_models::kuka_lwr4<double>();
  CHECK_EQUAL(Status::ok, free.start(q, test_mass(), Vector::Zero(), ImpedanceMode::hold));
  const auto away = free.step(q, Vector::Zero(), Vector::Zero());
  Vector at_limit = q;
  at_limit(6) = model.position_max_rad[6] - 0.5 * p.joint_limit_zone_rad;
  CHECK_EQUAL(Status::ok, near.start(at_limit, test_mass(), Vector::Zero(), ImpedanceMode::hold));
  const auto pushed = near.step(at_limit, Vector::Zero(), Vector::Zero());
  CHECK(pushed->joint_limit_active);
  CHECK_FALSE(away->joint_limit_active);
  // Joint 7 turns only the tool about its axis: the only torque on it is the repulsion.
  DOUBLES_EQUAL(-0.5 * p.joint_limit_torque_max_nm, pushed->torque(6), 1e-9);
}

TEST(CartesianImpedance, BadInputIsRefusedAndNothingChanges) {
  Controller controller = make();
  const Vector q = wiping_posture();
  CHECK_EQUAL(Status::invalid_state, controller.step(q, Vector::Zero(), Vector::Zero()).status());
  CHECK_EQUAL(Status::ok, controller.start(q, test_mass(), Vector::Zero(), ImpedanceMode::execute));
  const auto first = controller.step(q, Vector::Zero(), Vector::Zero());
  Vector bad = q;
  bad(2) = std::nan("");
  CHECK_EQUAL(Status::non_finite_input,
              controller.step(bad, Vector::Zero(), Vector::Zero()).status());
  CHECK((controller.torque() - first->torque).norm() == 0.0);
  wiper::CartesianTarget<double> target = controller.pose_of(q);
  target.orientation.coeffs() *= 0.1;
  CHECK_EQUAL(Status::degenerate_input, controller.set_target(target));
  target.orientation.coeffs() *= 10.0;
  target.velocity.x() = std::numeric_limits<double>::infinity();
  CHECK_EQUAL(Status::non_finite_input, controller.set_target(target));
  Mass singular = Mass::Zero();
  CHECK_EQUAL(Status::degenerate_input, controller.design_damping(q, singular));

  wiper::ImpedanceParameters<double> p;
  p.execute.damping_floor_n_s_m.z() = 0.0;  // a compliant normal without damping
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.gain_filter = 0.0;
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.tool_length_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(Status::non_finite_input, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.lift_at_end_m = -0.01;  // into the table
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.lift_at_end_m = p.position_error_max_m * 1.5;  // beyond what the error clip would pull
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.lift_at_end_m = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(Status::non_finite_input, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.landing_height_m = 0.0;  // no band to slow down in
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.landing_speed_fraction = 0.0;  // would never land
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p.landing_speed_fraction = 1.5;
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
  p = {};
  p.contact_damping_n_s_m = -1.0;
  CHECK_EQUAL(Status::out_of_range, Controller::create(lwr4(), table(), p).status());
}
