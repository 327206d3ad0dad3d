#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "result.hpp"
#include "scalar_math.hpp"

namespace wiper {

/// Which Denavit-Hartenberg convention a table is in.
enum class DhConvention : std::uint8_t {
  standard,  ///< T_i = RotZ(θ_i)·TransZ(d_i)·TransX(a_i)·RotX(α_i); joint i turns about z_{i−1}
  modified,  ///< T_i = RotX(α_{i−1})·TransX(a_{i−1})·RotZ(θ_i)·TransZ(d_i) (Craig); about z_i
};

/// One row of a DH table (metres, radians). For the modified convention `a` and `alpha` are
/// a_{i−1} and α_{i−1}, as the tables print them.
template <typename Scalar>
struct DhRow {
  Scalar a;
  Scalar alpha;
  Scalar d;
  Scalar theta_offset;
};

/// A serial arm of revolute joints: its DH table, the flange offset along the last z axis, and
/// the per-joint limits the safety layer enforces.
template <typename Scalar, int Joints>
struct ArmModel {
  static constexpr std::size_t kJoints = static_cast<std::size_t>(Joints);
  const char* name;
  DhConvention convention;
  std::array<DhRow<Scalar>, kJoints> rows;
  Scalar flange_d;  ///< from the last joint frame to the flange, along its z axis
  std::array<Scalar, kJoints> position_min_rad;
  std::array<Scalar, kJoints> position_max_rad;
  std::array<Scalar, kJoints> velocity_max_rad_s;
  std::array<Scalar, kJoints> torque_max_nm;
};

/// Forward kinematics and the geometric Jacobian of a fixed-size chain, allocation-free.
template <typename Scalar, int Joints>
class KinematicChain {
 public:
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;
  using Transform = Eigen::Matrix<Scalar, 4, 4>;
  using Jacobian = Eigen::Matrix<Scalar, 6, Joints>;

  /// non_finite_input for a NaN/Inf in the table or the limits; out_of_range for a limit
  /// range that is empty or a velocity/torque limit <= 0.
  static Result<KinematicChain> create(const ArmModel<Scalar, Joints>& model) {
    for (int i = 0; i < Joints; ++i) {
      const auto& r = model.rows[static_cast<std::size_t>(i)];
      const auto k = static_cast<std::size_t>(i);
      if (!is_finite(r.a) || !is_finite(r.alpha) || !is_finite(r.d) || !is_finite(r.theta_offset) ||
          !is_finite(model.position_min_rad[k]) || !is_finite(model.position_max_rad[k]) ||
          !is_finite(model.velocity_max_rad_s[k]) || !is_finite(model.torque_max_nm[k])) {
        return Status::non_finite_input;
      }
      if (!(model.position_min_rad[k] < model.position_max_rad[k]) ||
          !(model.velocity_max_rad_s[k] > Scalar(0)) || !(model.torque_max_nm[k] > Scalar(0))) {
        return Status::out_of_range;
      }
    }
    if (!is_finite(model.flange_d)) {
      return Status::non_finite_input;
    }
    KinematicChain chain;
    chain.model_ = model;
    return chain;
  }

  const ArmModel<Scalar, Joints>& model() const { return model_; }

  /// The flange pose in the base frame.
  Transform forward(const Vector& q) const {
    Transform t = Transform::Identity();
    for (int i = 0; i < Joints; ++i) {
      t = t * link(i, q(i));
    }
    return t * flange();
  }

  /// The geometric Jacobian at the flange, in the base frame: column i = [z_i × (p − p_i); z_i]
  /// for the axis z_i of joint i and a point p_i on it.
  void jacobian(const Vector& q, Jacobian& out) const {
    std::array<Eigen::Matrix<Scalar, 3, 1>, static_cast<std::size_t>(Joints)> axes;
    std::array<Eigen::Matrix<Scalar, 3, 1>, static_cast<std::size_t>(Joints)> origins;
    Transform t = Transform::Identity();
    for (int i = 0; i < Joints; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (model_.convention == DhConvention::standard) {
        // Joint i turns about the z axis of the frame before its link.
        axes[k] = t.template block<3, 1>(0, 2);
        origins[k] = t.template block<3, 1>(0, 3);
        t = t * link(i, q(i));
      } else {
        // Modified: about the z axis of its own frame, after RotX·TransX.
        t = t * link(i, q(i));
        axes[k] = t.template block<3, 1>(0, 2);
        origins[k] = t.template block<3, 1>(0, 3);
      }
    }
    t = t * flange();
    const Eigen::Matrix<Scalar, 3, 1> p = t.template block<3, 1>(0, 3);
    for (int i = 0; i < Joints; ++i) {
      const auto k = static_cast<std::size_t>(i);
      out.template block<3, 1>(0, i) = axes[k].cross(p - origins[k]);
      out.template block<3, 1>(3, i) = axes[k];
    }
  }

 private:
  KinematicChain() = default;

  Transform link(int i, Scalar q) const {
    const DhRow<Scalar>& r = model_.rows[static_cast<std::size_t>(i)];
    const Scalar theta = q + r.theta_offset;
    const Scalar ct = std::cos(theta);
    const Scalar st = std::sin(theta);
    const Scalar ca = std::cos(r.alpha);
    const Scalar sa = std::sin(r.alpha);
    Transform t;
    if (model_.convention == DhConvention::standard) {
      t << ct, -st * ca, st * sa, r.a * ct,  //
          st, ct * ca, -ct * sa, r.a * st,   //
          Scalar(0), sa, ca, r.d,            //
          Scalar(0), Scalar(0), Scalar(0), Scalar(1);
    } else {
      t << ct, -st, Scalar(0), r.a,          //
          st * ca, ct * ca, -sa, -sa * r.d,  //
          st * sa, ct * sa, ca, ca * r.d,    //
          Scalar(0), Scalar(0), Scalar(0), Scalar(1);
    }
    return t;
  }

  Transform flange() const {
    Transform t = Transform::Identity();
    t(2, 3) = model_.flange_d;
    return t;
  }

  ArmModel<Scalar, Joints> model_{};
};

}  // namespace wiper
