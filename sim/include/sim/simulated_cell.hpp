#pragma once

#include <Eigen/Core>

#include "algo/control/control_loop.hpp"
#include "algo/core/status.hpp"
#include "sim/bench_loop.hpp"
#include "sim/simulated_arm.hpp"

namespace wiper::sim {

/// A robot cell for host tests and `wipe sim`: the simulated arm behind the bench's bus and,
/// in front of it, the board's own control loop (`Loop`, a ControlLoop at any scalar and
/// capacities). Each tick is one 1 ms cycle as on the board: the loop takes the arm's last
/// answer, runs the link and the law, and sends the torque; the loop's background (the damping
/// design the tick asked for) runs right after, as the board's deferred interrupt does; the
/// arm moves under it and under the outside force given, and answers.
template <typename Loop>
class SimulatedCell {
 public:
  using Scalar = typename Loop::Vector::Scalar;
  using Tick = typename Loop::Tick;
  using Plan = typename Loop::Plan;

  explicit SimulatedCell(const SimulatedArm& arm) : arm_(arm), bench_(arm_) {}

  /// The loop's law for `dynamics` on `table` (ControlLoop::configure's errors).
  Status configure(const typename Loop::Controller::Dynamics& dynamics,
                   const TableFrame<Scalar>& table, const ImpedanceParameters<Scalar>& parameters) {
    return loop_.configure(dynamics, table, parameters);
  }

  /// Ticks until the link is ACTIVE and the law runs in HOLD at the measured pose (torque off,
  /// brakes on meanwhile). timeout if that takes more than `max_cycles`.
  Status power_up(int max_cycles = 500) {
    for (int k = 0; k < max_cycles && !loop_.started(); ++k) {
      tick();
    }
    return loop_.started() ? Status::ok : Status::timeout;
  }

  /// One cycle with `hand_force` (N, base frame) on the tool and the application's `request`
  /// (an execute request starts `plan` from `first_copy`).
  const Tick& tick(const Eigen::Vector3d& hand_force = Eigen::Vector3d::Zero(),
                   LoopRequest request = LoopRequest::none, const Plan* plan = nullptr,
                   std::size_t first_copy = 0) {
    const Tick& t = loop_.tick(bench_.link(), request, false, plan, first_copy);
    (void)loop_.background();
    arm_.set_external_force(hand_force);
    bench_.step_arm();
    return t;
  }

  const Loop& loop() const { return loop_; }
  SimulatedArm& arm() { return arm_; }
  const SimulatedArm& arm() const { return arm_; }
  BenchLoop& bench() { return bench_; }
  const BenchLoop& bench() const { return bench_; }

 private:
  SimulatedArm arm_;
  BenchLoop bench_;
  Loop loop_;
};

}  // namespace wiper::sim
