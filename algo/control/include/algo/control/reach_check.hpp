#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "algo/control/inverse_kinematics.hpp"
#include "algo/control/table_frame.hpp"
#include "algo/control/tool_point.hpp"
#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/geometry/polygon.hpp"

namespace wiper {

/// How far inside its limits the arm must stay to wipe at a point.
template <typename Scalar>
struct ReachLimits {
  /// Every joint this far from its limits: inside it the impedance law's joint-limit torque
  /// (ImpedanceParameters::joint_limit_zone_rad) pushes back and the stroke is not followed.
  Scalar joint_margin_rad = Scalar(0.15);
  /// The tool-point Jacobian's smallest singular value (m/rad for the linear rows): near a
  /// stretched or folded arm it falls to 0 and the tool cannot follow in that direction. The
  /// LWR4 has about 0.2 in the middle of its table band; 0.1 asks for half of that (the worst
  /// direction needs at most 10 rad/s of joint rate per m/s of the tool).
  Scalar min_singular_value = Scalar(0.1);
  Scalar position_tolerance_m = Scalar(1e-4);
};

/// Whether the arm can hold the tool point on table points with the tool normal to the table
/// (as EXECUTE does), by inverse kinematics from a seed posture, the joint margins and the
/// Jacobian's conditioning there. A plan's strokes and transits are checked with it before
/// the arm is asked to follow them.
template <typename Scalar, int Joints>
class ReachCheck {
 public:
  using Chain = KinematicChain<Scalar, Joints>;
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  struct Reach {
    Vector q = Vector::Zero();                   ///< the posture found
    Scalar smallest_singular_value = Scalar(0);  ///< of the 6 × Joints tool Jacobian at q
    Scalar joint_margin_rad = Scalar(0);         ///< the smallest distance of a joint to its limit
  };

  /// non_finite_input for NaN/Inf; out_of_range for negative limits or tool length.
  /// `seed`: a posture with the tool roughly normal to the table (elbow and wrist as wanted).
  static Result<ReachCheck> create(const Chain& chain, const TableFrame<Scalar>& table,
                                   Scalar tool_length_m, const Vector& seed,
                                   const ReachLimits<Scalar>& limits = {}) {
    if (!is_finite(tool_length_m) || !seed.allFinite() || !is_finite(limits.joint_margin_rad) ||
        !is_finite(limits.min_singular_value) || !is_finite(limits.position_tolerance_m)) {
      return Status::non_finite_input;
    }
    if (tool_length_m < Scalar(0) || limits.joint_margin_rad < Scalar(0) ||
        limits.min_singular_value < Scalar(0) || !(limits.position_tolerance_m > Scalar(0))) {
      return Status::out_of_range;
    }
    return ReachCheck(chain, table, tool_length_m, seed, limits);
  }

  /// The reach at table point p (on the table plane), solved from seed() every time: the
  /// posture is the one the point has, not one that depends on the way there (the redundancy
  /// is pulled toward the seed). non_finite_input for NaN/Inf; unreachable if no pose is
  /// found, or it is too near a limit or a singularity (then `found` still holds it).
  Status at(const Point2<Scalar>& p, Reach& found) const {
    if (!p.allFinite()) {
      return Status::non_finite_input;
    }
    Vector q;
    const Status solved =
        ik_.solve(chain_, table_.to_world(p.x(), p.y(), Scalar(0)), tool_rotation_, seed_, q);
    if (solved != Status::ok) {
      return solved;
    }
    found.q = q;
    found.joint_margin_rad = joint_margin(q);
    found.smallest_singular_value = smallest_singular_value(q);
    if (found.joint_margin_rad < limits_.joint_margin_rad ||
        found.smallest_singular_value < limits_.min_singular_value) {
      return Status::unreachable;
    }
    return Status::ok;
  }

  const Vector& seed() const { return seed_; }

 private:
  ReachCheck(const Chain& chain, const TableFrame<Scalar>& table, Scalar tool_length_m,
             const Vector& seed, const ReachLimits<Scalar>& limits)
      : chain_(chain), table_(table), seed_(seed), limits_(limits) {
    ik_.tool_length_m = tool_length_m;
    ik_.position_tolerance_m = limits.position_tolerance_m;
    ik_.orientation_tolerance = Scalar(10) * limits.position_tolerance_m;
    Eigen::Matrix<Scalar, 6, Joints> jacobian;
    Eigen::Matrix<Scalar, 3, 1> position;
    Matrix3 rotation;
    tool_point_kinematics(chain_, seed_, ik_.tool_length_m, jacobian, position, rotation);
    tool_rotation_ = table.tool_rotation_near(rotation);
  }

  Scalar joint_margin(const Vector& q) const {
    const auto& model = chain_.model();
    Scalar margin = Scalar(1e9);
    for (int i = 0; i < Joints; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const Scalar low = q(i) - model.position_min_rad[k];
      const Scalar high = model.position_max_rad[k] - q(i);
      margin = low < margin ? low : margin;
      margin = high < margin ? high : margin;
    }
    return margin;
  }

  // σ_min(J) = sqrt(λ_min(J·Jᵀ)) by inverse iteration on the 6 × 6 J·Jᵀ (its LDLT): no SVD
  // on the board. λ_min → 0 at a singularity, where the LDLT's pivots vanish too.
  Scalar smallest_singular_value(const Vector& q) const {
    Eigen::Matrix<Scalar, 6, Joints> jacobian;
    Eigen::Matrix<Scalar, 3, 1> position;
    Matrix3 rotation;
    tool_point_kinematics(chain_, q, ik_.tool_length_m, jacobian, position, rotation);
    const Eigen::Matrix<Scalar, 6, 6> jjt = jacobian * jacobian.transpose();
    const Eigen::LDLT<Eigen::Matrix<Scalar, 6, 6>> factor(jjt);
    if (factor.info() != Eigen::Success || !(factor.vectorD().minCoeff() > Scalar(0))) {
      return Scalar(0);
    }
    Eigen::Matrix<Scalar, 6, 1> x = Eigen::Matrix<Scalar, 6, 1>::Ones();
    Scalar largest_inverse = Scalar(0);
    for (int n = 0; n < 60; ++n) {
      const Eigen::Matrix<Scalar, 6, 1> y = factor.solve(x);
      largest_inverse = y.norm();  // → 1/λ_min as x converges to its eigenvector
      if (!(largest_inverse > Scalar(0)) || !is_finite(largest_inverse)) {
        return Scalar(0);
      }
      x = y / largest_inverse;
    }
    return sqrt(Scalar(1) / largest_inverse);
  }

  Chain chain_;
  TableFrame<Scalar> table_;
  Vector seed_;
  ReachLimits<Scalar> limits_;
  InverseKinematics<Scalar, Joints> ik_;
  Matrix3 tool_rotation_;
};

}  // namespace wiper
