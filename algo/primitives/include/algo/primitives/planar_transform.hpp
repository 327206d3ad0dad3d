#pragma once

#include <Eigen/Core>
#include <cmath>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// H of Eq. (7): where one copy of the stroke goes on the table. A 2-D similarity — uniform
/// scale s, rotation θ, translation t — acting on the first two (planar) degrees of freedom:
/// [x', y'] = s·R(θ)·[x, y] + t. Further degrees of freedom pass through unchanged.
template <typename Scalar>
class PlanarTransform {
 public:
  /// The identity: a stroke where it was taught.
  PlanarTransform() = default;

  /// non_finite_input for NaN/Inf; out_of_range for scale <= 0 or |rotation| >= 1e6 rad.
  static Result<PlanarTransform> create(double translation_x_m, double translation_y_m,
                                        double rotation_rad, double scale) {
    if (!std::isfinite(translation_x_m) || !std::isfinite(translation_y_m) ||
        !std::isfinite(rotation_rad) || !std::isfinite(scale)) {
      return Status::non_finite_input;
    }
    if (!(scale > 0.0) || !(std::fabs(rotation_rad) < 1e6)) {
      return Status::out_of_range;
    }
    PlanarTransform transform;
    double sine = 0.0;
    double cosine = 0.0;
    sin_cos(rotation_rad, sine, cosine);  // not libm: the same H on host and target
    transform.a_ = static_cast<Scalar>(scale * cosine);
    transform.b_ = static_cast<Scalar>(scale * sine);
    transform.tx_ = static_cast<Scalar>(translation_x_m);
    transform.ty_ = static_cast<Scalar>(translation_y_m);
    return transform;
  }

  /// Eq. (7): f̃ = H·f for a point of `Dofs` >= 2 coordinates.
  template <int Dofs>
  Eigen::Matrix<Scalar, Dofs, 1> apply(const Eigen::Matrix<Scalar, Dofs, 1>& point) const {
    static_assert(Dofs >= 2, "H acts on the two planar degrees of freedom");
    Eigen::Matrix<Scalar, Dofs, 1> out = point;
    out(0) = a_ * point(0) - b_ * point(1) + tx_;
    out(1) = b_ * point(0) + a_ * point(1) + ty_;
    return out;
  }

  /// The 3×3 homogeneous matrix [[s·cosθ, −s·sinθ, tx], [s·sinθ, s·cosθ, ty], [0, 0, 1]].
  Eigen::Matrix<Scalar, 3, 3> homogeneous() const {
    Eigen::Matrix<Scalar, 3, 3> h;
    h << a_, -b_, tx_, b_, a_, ty_, Scalar(0), Scalar(0), Scalar(1);
    return h;
  }

  Scalar scale() const { return sqrt(a_ * a_ + b_ * b_); }

 private:
  Scalar a_ = Scalar(1);  // s·cosθ
  Scalar b_ = Scalar(0);  // s·sinθ
  Scalar tx_ = Scalar(0);
  Scalar ty_ = Scalar(0);
};

}  // namespace wiper
