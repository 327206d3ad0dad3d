// The simulated arm (rigid-body LWR4 with a table) and the board's control law closed through
// the bus: teaching by hand, pressing with a constant force, contact lost. Host only (double).
#include "hal/mock/simulated_arm.hpp"

#include <array>
#include <cmath>

#include "algo/control/arm_models.hpp"
#include "algo/control/inverse_kinematics.hpp"
#include "algo/control/wiping_controller.hpp"
#include "hal/mock/guiding_hand.hpp"
#include "hal/mock/simulated_cell.hpp"
#include "lwr4_setup.hpp"
#include "stroke_models.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using Arm = wiper::hal::mock::SimulatedArm;
using V3 = Eigen::Vector3d;
using Vector = Arm::Vector;
constexpr std::size_t kKernels = 16;
using Controller = wiper::WipingController<double, kKernels, 8, 8>;
constexpr double kPi = 3.14159265358979323846;

Arm::Dynamics lwr4() {
  return wiper::test::lwr4_dynamics();
}

const V3 kTableOrigin(0.58, 0.0, 0.25);  // the middle of the LWR4's band with the tool down

wiper::TableFrame<double> table() {
  return wiper::TableFrame<double>::create(kTableOrigin, V3::UnitZ(), V3::UnitX()).value();
}

// The tool pointing down 5 cm over the table frame's origin (elbow up).
Vector start_posture() {
  return wiper::test::tool_down_posture(table(), 0.0, 0.0, 0.05);
}

using wiper::hal::mock::joint_array;

// The arm, the bus and the board's control law, ticking together.
struct Cell : wiper::hal::mock::SimulatedCell<Controller> {
  Cell()
      : SimulatedCell(Arm::create(lwr4(), kTableOrigin, V3::UnitZ(), {}, start_posture()).value()) {
    CHECK_EQUAL(Status::ok, controller().configure(lwr4(), table(), {}));
    CHECK_EQUAL(Status::ok, power_up());
  }

  Controller::Tick step(const V3& hand = V3::Zero()) {
    const auto t = tick(hand);
    CHECK_EQUAL(Status::ok, t.status());
    return t.value();
  }
};

}  // namespace

TEST_GROUP(SimulatedArm){};

TEST(SimulatedArm, GravityTorqueHoldsTheArmStillAndNoTorqueLetsItFall) {
  Arm held = Arm::create(lwr4(), kTableOrigin, V3::UnitZ(), {}, start_posture()).value();
  Arm falling = held;
  held.set_table_present(false);
  falling.set_table_present(false);
  wiper::hal::mock::JointPlant& a = held;
  wiper::hal::mock::JointPlant& b = falling;
  for (int k = 0; k < 1000; ++k) {
    a.advance(joint_array(lwr4().gravity(held.q(), V3(0, 0, -9.81))), 0.001f);
    b.advance({}, 0.001f);
  }
  CHECK((held.q() - start_posture()).cwiseAbs().maxCoeff() < 2e-3);  // float torques on the wire
  CHECK((falling.tool_position() - held.tool_position()).norm() > 0.1);
}

TEST(SimulatedArm, TeachModeFollowsTheHandThroughADemonstration) {
  static Cell cell;
  for (int k = 0; k < 1500; ++k) {
    cell.step();  // settle in HOLD after the brakes open
  }
  CHECK_EQUAL(Status::ok, cell.controller().teach());
  // The person: an ellipse 24 × 12 cm at 1.5 s a turn, 2 cm over the table, entered smoothly
  // from where the tool hovers.
  wiper::hal::mock::GuidingHand hand;
  hand.felt_mass_kg = 4.0;
  const V3 hover = cell.arm().tool_position();
  const V3 centre = table().to_world(0.0, 0.0, 0.02);
  double worst = 0.0;
  double sum = 0.0;
  double lag = 0.0;
  int counted = 0;
  for (int k = 0; k < 7000; ++k) {
    const double t = 0.001 * k;
    const double w = 2 * kPi / 1.5;
    const double blend = std::fmin(1.0, t / 1.0);  // the first second: from the hover point in
    const V3 on_ellipse = centre + V3(0.12 * std::sin(w * t), 0.06 * (1 - std::cos(w * t)), 0.0);
    const V3 target = (1 - blend) * hover + blend * on_ellipse;
    const V3 target_velocity =
        blend < 1.0 ? V3((on_ellipse - hover) / 1.0)
                    : V3(0.12 * w * std::cos(w * t), 0.06 * w * std::sin(w * t), 0.0);
    const V3 target_acceleration =
        blend < 1.0 ? V3::Zero()
                    : V3(-0.12 * w * w * std::sin(w * t), 0.06 * w * w * std::cos(w * t), 0.0);
    const auto tick = cell.step(hand.force(target, target_velocity, cell.arm().tool_position(),
                                           cell.arm().tool_velocity(), target_acceleration));
    CHECK(tick.mode == wiper::ImpedanceMode::teach);
    if (t > 2.0) {
      // What the board records (the tool point in the plane) against the demonstration's
      // path: the distance to the ellipse (the hand drags the tool a little behind it in time,
      // which the learnt period and shape do not care about), and the lag in time.
      const V3 recorded =
          table().to_world(tick.tool_plane.x(), tick.tool_plane.y(), tick.tool_plane.z());
      double nearest = 1.0;
      for (int j = 0; j < 2000; ++j) {
        const double a = 2 * kPi * j / 2000.0;
        const V3 p = centre + V3(0.12 * std::sin(a), 0.06 * (1 - std::cos(a)), 0.0);
        nearest = std::fmin(nearest, (recorded - p).head<2>().norm());
      }
      worst = std::fmax(worst, nearest);
      sum += nearest;
      lag = std::fmax(lag, (recorded - target).head<2>().norm());
      ++counted;
    }
  }
  CHECK_TEXT(worst < 0.006, "the hand's path is reproduced within a few millimetres");
  CHECK(sum / counted < 0.002);
  CHECK(lag < 0.02);  // and at most 2 cm behind the hand
  CHECK_EQUAL(0u, cell.loop().bus().counters().crc + cell.loop().bus().counters().lost);
}

TEST(SimulatedArm, ExecutePressesWithTheNormalForceWhileWipingAndGuardsALostContact) {
  static Cell cell;
  for (int k = 0; k < 1000; ++k) {
    cell.step();
  }
  // Three copies of a stroke ~21 × 9 cm at 2.5 s a period, around the table frame's origin.
  wiper::TrajectoryGeneratorParameters<double> generator;
  generator.oscillator.step = 0.001 / 2.5;
  const auto models = wiper::test::synthetic_stroke_models<double, kKernels>();
  const wiper::Point2<double> anchor(models[0].evaluate(0.0), models[1].evaluate(0.0));
  const wiper::Point2<double> centred = 0.5 * anchor;  // the half-size stroke around (0, 0)
  const std::array<wiper::ExecutionCopy<double>, 3> copies{
      {{centred, 0.0, 0.5, 0, 0}, {centred, 0.0, 0.5, 0, 0}, {centred, 0.0, 0.5, 0, 0}}};
  CHECK_EQUAL(Status::ok, cell.controller().execute(models, generator, copies, {}, anchor));
  double force_sum = 0.0;
  double force_worst = 0.0;
  int samples = 0;
  double worst_tracking = 0.0;
  for (int k = 0; k < 9000; ++k) {
    const auto tick = cell.step();
    CHECK(tick.mode == wiper::ImpedanceMode::execute);
    if (k > 3000 && tick.execution == wiper::ExecutionState::stroke) {
      const double f = cell.arm().contact_normal_force();
      force_sum += f;
      force_worst = std::fmax(force_worst, std::fabs(f - 10.0));
      ++samples;
      worst_tracking = std::fmax(worst_tracking, (tick.desired - tick.tool_plane.head<2>()).norm());
    }
  }
  CHECK(samples > 3000);
  DOUBLES_EQUAL(10.0, force_sum / samples, 0.5);
  CHECK_TEXT(force_worst < 1.0, "the normal force stays within ±10 % of F_n in steady contact");
  CHECK(worst_tracking < 0.03);

  // The table goes away: the tool falls toward where it was, no faster than the guard allows,
  // and stops beyond the allowed depth.
  cell.arm().set_table_present(false);
  double fastest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    cell.step();
    fastest = std::fmax(fastest, -cell.arm().tool_velocity().z());
  }
  const double guard = cell.controller().impedance().parameters().normal_speed_guard_m_s;
  CHECK_TEXT(fastest < guard, "the normal speed stays under the guard");
  CHECK(cell.arm().tool_position().z() > kTableOrigin.z() - 0.05);
}
