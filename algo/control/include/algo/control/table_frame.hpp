#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// The wiping plane in the arm's base frame (§III: the generator's two coordinates live in
/// it): an origin, the unit normal n pointing away from the table, and in-plane axes u, v with
/// (u, v, n) right-handed. Maps the generator's (x, y) to an end-effector pose pressing into
/// the table, and measured positions back to (x, y, height).
template <typename Scalar>
class TableFrame {
 public:
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  /// `u_hint` gives the direction of the plane's x axis (projected into the plane).
  /// non_finite_input for NaN/Inf; degenerate_input for a zero normal or a u_hint along it.
  static Result<TableFrame> create(const Vector3& origin, const Vector3& normal,
                                   const Vector3& u_hint) {
    if (!origin.allFinite() || !normal.allFinite() || !u_hint.allFinite()) {
      return Status::non_finite_input;
    }
    const Scalar n_norm = normal.norm();
    if (!(n_norm > Scalar(1e-9))) {
      return Status::degenerate_input;
    }
    TableFrame frame;
    frame.origin_ = origin;
    frame.n_ = normal / n_norm;
    const Vector3 in_plane = u_hint - frame.n_ * frame.n_.dot(u_hint);
    const Scalar u_norm = in_plane.norm();
    if (!(u_norm > Scalar(1e-6) * (u_hint.norm() > Scalar(0) ? u_hint.norm() : Scalar(1)))) {
      return Status::degenerate_input;
    }
    frame.u_ = in_plane / u_norm;
    frame.v_ = frame.n_.cross(frame.u_);
    return frame;
  }

  /// The point at plane coordinates (x, y) and `height` above the table.
  Vector3 to_world(Scalar x, Scalar y, Scalar height = Scalar(0)) const {
    return origin_ + u_ * x + v_ * y + n_ * height;
  }

  /// Plane coordinates (x, y, height) of a point.
  Vector3 to_plane(const Vector3& p) const {
    const Vector3 d = p - origin_;
    return Vector3(u_.dot(d), v_.dot(d), n_.dot(d));
  }

  /// The tool orientation for wiping: its z axis into the table (−n), its x axis along u.
  Matrix3 tool_rotation() const {
    Matrix3 r;
    r.col(0) = u_;
    r.col(1) = -v_;
    r.col(2) = -n_;
    return r;
  }

  /// The pressing orientation (tool z into the table) nearest to `current`: the smallest
  /// rotation that turns current's z axis onto −n, so the turn about the tool's own axis (which
  /// wiping does not care about) stays where the arm has it.
  Matrix3 tool_rotation_near(const Matrix3& current) const;

  const Vector3& origin() const { return origin_; }
  const Vector3& normal() const { return n_; }
  const Vector3& u() const { return u_; }
  const Vector3& v() const { return v_; }

 private:
  TableFrame() = default;

  Vector3 origin_ = Vector3::Zero();
  Vector3 n_ = Vector3::UnitZ();
  Vector3 u_ = Vector3::UnitX();
  Vector3 v_ = Vector3::UnitY();
};

template <typename Scalar>
auto TableFrame<Scalar>::tool_rotation_near(const Matrix3& current) const -> Matrix3 {
  const Eigen::Quaternion<Scalar> swing =
      Eigen::Quaternion<Scalar>::FromTwoVectors(current.col(2), Vector3(-n_));
  return swing.toRotationMatrix() * current;
}

// On the host these compile once, in algo/control/src/ (float and double), and every other
// translation unit links them: each would otherwise compile the same decompositions again.
// The board builds instantiate them where used (the code the size and tick budgets measure).
#ifdef WIPER_ALGO_CONTROL_INSTANCES
extern template class TableFrame<float>;
extern template class TableFrame<double>;
#endif

}  // namespace wiper
