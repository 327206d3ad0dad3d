// The simulated arm (rigid-body LWR4 with a table) and the board's control loop closed through
// the bus: teaching by hand, pressing with a constant force, contact lost. Host only (double).
#include "sim/simulated_arm.hpp"

#include <array>
#include <cmath>

#include "algo/control/control_loop.hpp"
#include "algo/control/lwr4_cell.hpp"
#include "sim/guiding_hand.hpp"
#include "sim/lwr4_arm.hpp"
#include "sim/simulated_cell.hpp"
#include "stroke_models.hpp"
#include "unit_test.hpp"

namespace {

using wiper::Status;
using Arm = wiper::sim::SimulatedArm;
using V3 = Eigen::Vector3d;
using Vector = Arm::Vector;
constexpr std::size_t kKernels = 16;
using Loop = wiper::ControlLoop<double, kKernels, 8, 8>;
using Controller = Loop::Controller;
constexpr double kPi = 3.14159265358979323846;

Arm::Dynamics lwr4() {
  return wiper::Lwr4Cell<double>::dynamics().value();
}

// The cell's default table: the middle of the LWR4's band with the tool down.
wiper::TableFrame<double> table() {
  return wiper::Lwr4Cell<double>::default_table();
}

// The tool pointing down 5 cm over the table frame's origin (elbow up).
Vector start_posture() {
  return wiper::Lwr4Cell<double>::start_posture(lwr4(), table()).value();
}

std::array<float, 7> joint_array(const Vector& v) {
  std::array<float, 7> a{};
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = static_cast<float>(v(static_cast<Eigen::Index>(i)));
  }
  return a;
}

// The arm, the bus and the board's control loop, ticking together.
struct Cell : wiper::sim::SimulatedCell<Loop> {
  Cell() : SimulatedCell(wiper::sim::simulated_lwr4(table()).value()) {
    CHECK_EQUAL(Status::ok, configure(lwr4(), table(), {}));
    CHECK_EQUAL(Status::ok, power_up());
  }

  const Controller::Tick& step(const V3& hand = V3::Zero(),
                               wiper::LoopRequest request = wiper::LoopRequest::none,
                               const Plan* plan = nullptr) {
    const Tick& t = tick(hand, request, plan);
    CHECK_EQUAL(Status::ok, t.request);
    CHECK(t.law_ran);
    return t.law;
  }
};

}  // namespace

TEST_GROUP(SimulatedArm){};

TEST(SimulatedArm, GravityTorqueHoldsTheArmStillAndNoTorqueLetsItFall) {
  Arm held = wiper::sim::simulated_lwr4(table()).value();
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
  cell.step(V3::Zero(), wiper::LoopRequest::teach);
  // The person: an ellipse 24 × 12 cm at 1.5 s a turn, 2 cm over the table, entered smoothly
  // from where the tool hovers.
  wiper::sim::GuidingHand hand;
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
  const auto& counters = cell.bench().link().bus().counters();
  CHECK_EQUAL(0u, counters.crc + counters.lost);
}

TEST(SimulatedArm, ExecutePressesWithTheNormalForceWhileWipingAndGuardsALostContact) {
  static Cell cell;
  for (int k = 0; k < 1000; ++k) {
    cell.step();
  }
  // Six copies of a stroke ~21 × 9 cm at 2.5 s a period, around the table frame's origin: the
  // plan lasts past the table's removal below (when it is done, the loop holds).
  wiper::TrajectoryGeneratorParameters<double> generator;
  generator.oscillator.step = 0.001 / 2.5;
  const auto models = wiper::test::synthetic_stroke_models<double, kKernels>();
  const wiper::Point2<double> anchor(models[0].evaluate(0.0), models[1].evaluate(0.0));
  const wiper::Point2<double> centred = 0.5 * anchor;  // the half-size stroke around (0, 0)
  std::array<wiper::ExecutionCopy<double>, 6> copies{};
  copies.fill({centred, 0.0, 0.5, 0, 0});
  static Loop::Plan plan;
  CHECK_EQUAL(Status::ok, plan.prepare(models, generator, copies, {}, anchor));
  cell.step(V3::Zero(), wiper::LoopRequest::execute, &plan);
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
  const double guard = cell.loop().controller().impedance().parameters().normal_speed_guard_m_s;
  CHECK_TEXT(fastest < guard, "the normal speed stays under the guard");
  CHECK(cell.arm().tool_position().z() > table().origin().z() - 0.05);
}
