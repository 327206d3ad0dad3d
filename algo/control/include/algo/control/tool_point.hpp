#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()

#include "algo/control/kinematic_chain.hpp"

namespace wiper {

/// The pose and the Jacobian of a tool point `tool_length` along the flange's z axis: what the
/// controller controls and what the simulated table touches. The linear rows move the flange's
/// Jacobian to the tool: J_v,tool = J_v + J_ω × r for r = R·[0 0 ℓ]ᵀ (v_tool = v + ω × r).
template <typename Scalar, int Joints>
void tool_point_kinematics(const KinematicChain<Scalar, Joints>& chain,
                           const Eigen::Matrix<Scalar, Joints, 1>& q, Scalar tool_length,
                           Eigen::Matrix<Scalar, 6, Joints>& jacobian,
                           Eigen::Matrix<Scalar, 3, 1>& position,
                           Eigen::Matrix<Scalar, 3, 3>& rotation) {
  typename KinematicChain<Scalar, Joints>::Frames frames;
  chain.link_frames(q, frames);
  tool_point_kinematics(chain, frames, tool_length, jacobian, position, rotation);
}

/// The same from the link frames at q already computed (KinematicChain::link_frames).
template <typename Scalar, int Joints>
void tool_point_kinematics(const KinematicChain<Scalar, Joints>& chain,
                           const typename KinematicChain<Scalar, Joints>::Frames& frames,
                           Scalar tool_length, Eigen::Matrix<Scalar, 6, Joints>& jacobian,
                           Eigen::Matrix<Scalar, 3, 1>& position,
                           Eigen::Matrix<Scalar, 3, 3>& rotation) {
  chain.jacobian(frames, jacobian);
  const typename KinematicChain<Scalar, Joints>::Transform flange = chain.flange_pose(frames);
  rotation = flange.template block<3, 3>(0, 0);
  const Eigen::Matrix<Scalar, 3, 1> offset = rotation.col(2) * tool_length;
  position = flange.template block<3, 1>(0, 3) + offset;
  for (int i = 0; i < Joints; ++i) {
    const Eigen::Matrix<Scalar, 3, 1> angular = jacobian.template block<3, 1>(3, i);
    jacobian.template block<3, 1>(0, i) += angular.cross(offset);
  }
}

}  // namespace wiper
