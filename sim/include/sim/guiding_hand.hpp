#pragma once

#include <Eigen/Core>
#include <cmath>

namespace wiper::sim {

/// A person's hand on the tool: a spring-damper from the tool point to where the hand is, plus
/// the push a person gives ahead of time to accelerate what they feel they are moving (their
/// internal model of the arm's inertia, `felt_mass_kg`), with the force a hand can give capped. It
/// guides the arm through a demonstration (teaching) or pulls it away (a push). With `in_plane`,
/// only the components in the plane with the given normal act: the person pushes sideways and
/// leaves the pressing to the arm.
struct GuidingHand {
  double stiffness_n_m = 4000.0;
  double damping_n_s_m = 100.0;
  double felt_mass_kg = 0.0;
  double force_max_n = 300.0;

  Eigen::Vector3d force(const Eigen::Vector3d& hand, const Eigen::Vector3d& hand_velocity,
                        const Eigen::Vector3d& tool, const Eigen::Vector3d& tool_velocity,
                        const Eigen::Vector3d& hand_acceleration = Eigen::Vector3d::Zero()) const {
    Eigen::Vector3d f = stiffness_n_m * (hand - tool) +
                        damping_n_s_m * (hand_velocity - tool_velocity) +
                        felt_mass_kg * hand_acceleration;
    const double magnitude = f.norm();
    if (magnitude > force_max_n) {
      f *= force_max_n / magnitude;
    }
    return f;
  }

  Eigen::Vector3d force_in_plane(const Eigen::Vector3d& hand, const Eigen::Vector3d& tool,
                                 const Eigen::Vector3d& tool_velocity,
                                 const Eigen::Vector3d& normal) const {
    Eigen::Vector3d f = force(hand, Eigen::Vector3d::Zero(), tool, tool_velocity);
    f -= normal * normal.dot(f);
    return f;
  }
};

}  // namespace wiper::sim
