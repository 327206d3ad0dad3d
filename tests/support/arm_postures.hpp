#pragma once

#include <Eigen/Core>

namespace wiper::test {

/// The pose test vectors' joint angles (../shared/reference/control-kinematics-bus.md §2.3):
/// qa, an arbitrary posture, and qr, Franka's "ready" posture.
inline Eigen::Matrix<double, 7, 1> posture_qa() {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.1, -0.2, 0.3, -1.2, 0.5, 1.0, -0.4;
  return q;
}

inline Eigen::Matrix<double, 7, 1> posture_qr() {
  constexpr double kPi = 3.14159265358979323846;
  Eigen::Matrix<double, 7, 1> q;
  q << 0.0, -kPi / 4, 0.0, -3 * kPi / 4, 0.0, kPi / 2, kPi / 4;
  return q;
}

}  // namespace wiper::test
