#pragma once

// The simulated LWR4 as host tests set it up: its dynamics with the drives' rotor inertia, and
// a posture with the tool pointing down over a table point. Host tests only (double).

#include "algo/control/arm_models.hpp"
#include "algo/control/impedance_parameters.hpp"
#include "algo/control/inverse_kinematics.hpp"
#include "hal/mock/simulated_arm.hpp"
#include "unit_test.hpp"

namespace wiper::test {

inline hal::mock::SimulatedArm::Dynamics lwr4_dynamics() {
  hal::mock::SimulatedArm::Dynamics dynamics =
      hal::mock::SimulatedArm::Dynamics::create(arm_models::kuka_lwr4<double>(),
                                                arm_models::kuka_lwr4_inertia<double>())
          .value();
  CHECK_EQUAL(Status::ok, dynamics.set_rotor_inertia(arm_models::drive_rotor_inertia<double>()));
  return dynamics;
}

/// The tool pointing down `height_m` over the table point (x, y), elbow up.
inline hal::mock::SimulatedArm::Vector tool_down_posture(const TableFrame<double>& table, double x,
                                                         double y, double height_m) {
  const hal::mock::SimulatedArm::Dynamics dynamics = lwr4_dynamics();
  InverseKinematics<double, 7> ik;
  ik.tool_length_m = ImpedanceParameters<double>{}.tool_length_m;
  const hal::mock::SimulatedArm::Vector seed = arm_models::kuka_lwr4_tool_down<double>();
  hal::mock::SimulatedArm::Vector q;
  const Eigen::Matrix3d seed_rotation = dynamics.chain().forward(seed).topLeftCorner<3, 3>();
  CHECK_EQUAL(Status::ok, ik.solve(dynamics.chain(), table.to_world(x, y, height_m),
                                   table.tool_rotation_near(seed_rotation), seed, q));
  return q;
}

}  // namespace wiper::test
