#pragma once

#include <array>

#include "algo/core/result.hpp"
#include "hal/mock/bench_loop.hpp"
#include "hal/mock/simulated_arm.hpp"

namespace wiper::hal::mock {

inline SimulatedArm::Vector joint_vector(const std::array<float, bus::kJoints>& a) {
  SimulatedArm::Vector v;
  for (int i = 0; i < 7; ++i) {
    v(i) = static_cast<double>(a[static_cast<std::size_t>(i)]);
  }
  return v;
}

inline std::array<float, bus::kJoints> joint_array(const SimulatedArm::Vector& v) {
  std::array<float, bus::kJoints> a{};
  for (int i = 0; i < 7; ++i) {
    a[static_cast<std::size_t>(i)] = static_cast<float>(v(i));
  }
  return a;
}

/// A robot cell for host tests and `wipe sim`: the simulated arm behind the bus and a board-
/// side control law (a WipingController in double) in front of it. Each tick is one 1 ms
/// cycle: the law computes a torque from the last state received, the bus carries it, the arm
/// moves under it and under the outside force given, and answers.
template <typename Controller>
class SimulatedCell {
 public:
  explicit SimulatedCell(const SimulatedArm& arm) : arm_(arm), loop_(arm_) {}

  Controller& controller() { return controller_; }
  const Controller& controller() const { return controller_; }
  SimulatedArm& arm() { return arm_; }
  const BenchLoop& loop() const { return loop_; }
  BenchLoop& loop() { return loop_; }

  /// Brings the link to ACTIVE (torque off, brakes on meanwhile) and starts the controller in
  /// HOLD at the measured pose. timeout if the link does not come up in `max_cycles`.
  Status power_up(int max_cycles = 500) {
    for (int k = 0; k < max_cycles && loop_.link().state() != bus::LinkState::active; ++k) {
      loop_.cycle({}, true);
    }
    if (loop_.link().state() != bus::LinkState::active) {
      return Status::timeout;
    }
    return controller_.start(joint_vector(loop_.state().position_rad),
                             joint_vector(loop_.state().applied_torque_nm));
  }

  /// One control tick with `hand_force` (N, base frame) on the tool.
  Result<typename Controller::Tick> tick(
      const Eigen::Vector3d& hand_force = Eigen::Vector3d::Zero()) {
    const bus::JointState& s = loop_.state();
    Result<typename Controller::Tick> t =
        controller_.tick(joint_vector(s.position_rad), joint_vector(s.velocity_rad_s));
    if (!t.ok()) {
      return t;
    }
    arm_.set_external_force(hand_force);
    loop_.cycle(joint_array(t->torque), true);
    if (controller_.damping_due()) {
      (void)controller_.redesign_damping();  // between ticks, as the board's background does
    }
    return t;
  }

 private:
  SimulatedArm arm_;
  BenchLoop loop_;
  Controller controller_;
};

}  // namespace wiper::hal::mock
