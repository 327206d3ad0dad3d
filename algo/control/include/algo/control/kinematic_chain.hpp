#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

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
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Transform = Eigen::Matrix<Scalar, 4, 4>;
  using Jacobian = Eigen::Matrix<Scalar, 6, Joints>;
  /// One pose per link, in the base frame (see link_frames).
  using Frames = std::array<Transform, static_cast<std::size_t>(Joints)>;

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
    // The twists are constants of the table: their sines and cosines once, not per call.
    for (std::size_t k = 0; k < kJoints; ++k) {
      chain.cos_alpha_[k] = std::cos(model.rows[k].alpha);
      chain.sin_alpha_[k] = std::sin(model.rows[k].alpha);
    }
    return chain;
  }

  const ArmModel<Scalar, Joints>& model() const { return model_; }

  /// The flange pose in the base frame.
  Transform forward(const Vector& q) const {
    Transform t = Transform::Identity();
    for (int i = 0; i < Joints; ++i) {
      t = compose(t, link(i, q(i)));
    }
    return compose(t, flange());
  }

  /// Every link's pose in the base frame: frames[i] = A_1·…·A_{i+1}, the DH frame that is
  /// rigidly attached to link i in both conventions (what inertia tables are written in). One
  /// sine/cosine pair per joint; the products are affine (3×4), not full 4×4.
  void link_frames(const Vector& q, Frames& frames) const {
    frames[0] = link(0, q(0));
    for (std::size_t k = 1; k < kJoints; ++k) {
      compose_into(frames[k - 1], link(static_cast<int>(k), q(static_cast<int>(k))), frames[k]);
    }
  }

  /// Joint i's unit axis and a point on it, in the base frame, read off link_frames' output.
  /// Standard DH turns joint i about z_{i−1} through o_{i−1} (the base frame's for i = 0);
  /// modified DH about z_i through o_i.
  void joint_axis(const Frames& frames, int i, Vector3& axis, Vector3& point) const {
    if (model_.convention == DhConvention::modified) {
      const Transform& t = frames[static_cast<std::size_t>(i)];
      axis = t.template block<3, 1>(0, 2);
      point = t.template block<3, 1>(0, 3);
    } else if (i == 0) {
      axis = Vector3(Scalar(0), Scalar(0), Scalar(1));
      point = Vector3::Zero();
    } else {
      const Transform& t = frames[static_cast<std::size_t>(i - 1)];
      axis = t.template block<3, 1>(0, 2);
      point = t.template block<3, 1>(0, 3);
    }
  }

  /// The flange pose from link_frames' output (no trigonometry).
  Transform flange_pose(const Frames& frames) const {
    return compose(frames[kJoints - 1], flange());
  }

  /// The geometric Jacobian at the flange, in the base frame: column i = [z_i × (p − p_i); z_i]
  /// for the axis z_i of joint i and a point p_i on it.
  void jacobian(const Vector& q, Jacobian& out) const {
    Frames frames;
    link_frames(q, frames);
    jacobian(frames, out);
  }

  /// The same from link frames already computed (link_frames), so one forward kinematics
  /// serves the Jacobian, the pose and the dynamics of a control tick.
  void jacobian(const Frames& frames, Jacobian& out) const {
    const Vector3 p = flange_pose(frames).template block<3, 1>(0, 3);
    Vector3 axis;
    Vector3 point;
    for (int i = 0; i < Joints; ++i) {
      joint_axis(frames, i, axis, point);
      out.template block<3, 1>(0, i) = axis.cross(p - point);
      out.template block<3, 1>(3, i) = axis;
    }
  }

 private:
  static constexpr std::size_t kJoints = static_cast<std::size_t>(Joints);

  KinematicChain() = default;

  /// a·b for rigid transforms: the bottom row is (0 0 0 1) in both, so 36 multiplications
  /// instead of a 4×4 product's 64.
  static Transform compose(const Transform& a, const Transform& b) {
    Transform t;
    compose_into(a, b, t);
    return t;
  }
  /// The same, written straight into `out` (which must not be `a` or `b`).
  static void compose_into(const Transform& a, const Transform& b, Transform& out) {
    out.template topLeftCorner<3, 3>().noalias() =
        a.template topLeftCorner<3, 3>() * b.template topLeftCorner<3, 3>();
    out.template topRightCorner<3, 1>().noalias() =
        a.template topLeftCorner<3, 3>() * b.template topRightCorner<3, 1>();
    out.template topRightCorner<3, 1>() += a.template topRightCorner<3, 1>();
    out.template bottomRows<1>() << Scalar(0), Scalar(0), Scalar(0), Scalar(1);
  }

  Transform link(int i, Scalar q) const {
    const auto k = static_cast<std::size_t>(i);
    const DhRow<Scalar>& r = model_.rows[k];
    const Scalar theta = q + r.theta_offset;
    Scalar st;
    Scalar ct;
    sin_cos(theta, st, ct);  // not libm: fast on the board, the same bits on the host
    const Scalar ca = cos_alpha_[k];
    const Scalar sa = sin_alpha_[k];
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
  std::array<Scalar, kJoints> cos_alpha_{};
  std::array<Scalar, kJoints> sin_alpha_{};
};

}  // namespace wiper
