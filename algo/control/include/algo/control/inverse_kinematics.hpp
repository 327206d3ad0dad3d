#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "algo/control/kinematic_chain.hpp"
#include "algo/control/tool_point.hpp"
#include "algo/core/result.hpp"

namespace wiper {

/// Solves for joint angles that put the tool point at a pose, by damped least squares
/// (Levenberg-Marquardt on the pose error, Δq = Jᵀ(J·Jᵀ + λ²I)⁻¹·e), starting from a seed: the
/// answer is the solution near the seed (elbow and wrist as in the seed): the redundancy is
/// pulled toward the seed in the null space, Δq += (I − J⁺J)·k·(q_seed − q). For setting up an
/// arm (a start posture over the table), not for the 1 kHz loop.
template <typename Scalar, int Joints>
struct InverseKinematics {
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Scalar tool_length_m = Scalar(0);
  Scalar damping = Scalar(0.05);
  Scalar step_max_rad = Scalar(0.2);  ///< per iteration and joint
  Scalar posture_gain = Scalar(0.2);  ///< of the pull toward the seed, per iteration
  int iterations = 500;
  Scalar position_tolerance_m = Scalar(1e-5);
  Scalar orientation_tolerance = Scalar(1e-4);

  /// non_finite_input for NaN/Inf; unreachable if no pose within the tolerances is found near
  /// the seed (out of reach, or only beyond a joint limit); `q` is written only on success.
  Status solve(const KinematicChain<Scalar, Joints>& chain, const Vector3& position,
               const Matrix3& rotation, const Vector& seed, Vector& q) const;
};

template <typename Scalar, int Joints>
Status InverseKinematics<Scalar, Joints>::solve(const KinematicChain<Scalar, Joints>& chain,
                                                const Vector3& position, const Matrix3& rotation,
                                                const Vector& seed, Vector& q) const {
  if (!position.allFinite() || !rotation.allFinite() || !seed.allFinite()) {
    return Status::non_finite_input;
  }
  const auto& model = chain.model();
  const Eigen::Quaternion<Scalar> wanted(rotation);
  Vector x = seed;
  Eigen::Matrix<Scalar, 6, Joints> jacobian;
  Vector3 at;
  Matrix3 now;
  Scalar gain = posture_gain;
  for (int n = 0; n < iterations; ++n) {
    tool_point_kinematics(chain, x, tool_length_m, jacobian, at, now);
    Eigen::Quaternion<Scalar> difference = wanted * Eigen::Quaternion<Scalar>(now).conjugate();
    if (difference.w() < Scalar(0)) {
      difference.coeffs() = -difference.coeffs();
    }
    Eigen::Matrix<Scalar, 6, 1> error;
    error.template head<3>() = position - at;
    error.template tail<3>() = Scalar(2) * difference.vec();
    if (error.template head<3>().norm() < position_tolerance_m &&
        error.template tail<3>().norm() < orientation_tolerance) {
      for (int i = 0; i < Joints; ++i) {
        const auto k = static_cast<std::size_t>(i);
        if (x(i) < model.position_min_rad[k] || x(i) > model.position_max_rad[k]) {
          return Status::unreachable;
        }
      }
      q = x;
      return Status::ok;
    }
    Eigen::Matrix<Scalar, 6, 6> jjt = jacobian * jacobian.transpose();
    jjt.diagonal().array() += damping * damping;
    const Eigen::LDLT<Eigen::Matrix<Scalar, 6, 6>> factor(jjt);
    Vector step = jacobian.transpose() * factor.solve(error);
    // The damped projector leaks a little of the pull into the task: let it fade so the last
    // iterations converge on the pose alone.
    gain *= Scalar(0.98);
    const Vector pull = gain * (seed - x);
    step += pull - jacobian.transpose() * factor.solve(jacobian * pull);
    const Scalar largest = step.cwiseAbs().maxCoeff();
    if (largest > step_max_rad) {
      step *= step_max_rad / largest;
    }
    x += step;
  }
  return Status::unreachable;
}

// On the host these compile once, in algo/control/src/ (float and double), and every other
// translation unit links them: each would otherwise compile the same decompositions again.
// The board builds instantiate them where used (the code the size and tick budgets measure).
#ifdef WIPER_ALGO_CONTROL_INSTANCES
extern template struct InverseKinematics<float, 7>;
extern template struct InverseKinematics<double, 7>;
#endif

}  // namespace wiper
