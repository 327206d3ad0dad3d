#pragma once

#include <Eigen/Core>
#include <cmath>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// Parameters of the smoothing filter, Eqs. (8)-(9), and the §III-C velocity limit.
struct SecondOrderFilterParameters {
  double damping = 120.0;     ///< d [N·s/m]
  double mass = 1.0;          ///< m [kg]
  double stiffness = 3600.0;  ///< k [N/m]: with d = 2√(k·m) critically damped at 60 rad/s,
                              ///< so y lags a moving f̃ by d/k = 33 ms
  double dt = 0.001;          ///< control period [s]
  double max_speed = 0.5;     ///< |ẏ| limit [m/s] over all degrees of freedom
  /// |ÿ| limit [m/s²]: the filter's answer to a jump of f̃ (H switched) starts with β_y times
  /// the jump (3 600 s⁻² · 1 cm = 36 m/s²), which the arm cannot follow without its torques
  /// jumping and the contact force with them; strokes keep within it (the executor's period).
  double max_acceleration = 6.0;
};

/// ÿ + α_y·ẏ + β_y·(y − f̃) = 0 with α_y = d/m, β_y = k/m (Eqs. (8)-(9)): the set-point y follows
/// the desired position f̃ smoothly, also when f̃ jumps (H switched at a wrap) or moves.
///
/// Discretised exactly for f̃ held over each control period (zero-order hold): x' = Φx + Γf̃
/// with Φ = e^{A·dt}, so the filter is stable for every d, m, k > 0 and every dt. Φ and Γ are
/// computed once, in double. After each step the change of ẏ is limited to max_acceleration·dt
/// (the position then moves by the mean velocity) and the speed |ẏ| to max_speed (the velocity
/// is projected onto that ball and the position moves by ẏ·dt), so one step never moves y by
/// more than max_speed·dt nor changes ẏ by more than max_acceleration·dt.
template <typename Scalar, int Dofs>
class SecondOrderFilter {
 public:
  using Vector = Eigen::Matrix<Scalar, Dofs, 1>;

  /// non_finite_input for NaN/Inf anywhere; out_of_range unless d >= 0, m, k, dt, max_speed,
  /// max_acceleration > 0.
  static Result<SecondOrderFilter> create(const SecondOrderFilterParameters& p,
                                          const Vector& initial_position) {
    if (!std::isfinite(p.damping) || !std::isfinite(p.mass) || !std::isfinite(p.stiffness) ||
        !std::isfinite(p.dt) || !std::isfinite(p.max_speed) || !std::isfinite(p.max_acceleration) ||
        !all_finite(initial_position)) {
      return Status::non_finite_input;
    }
    if (p.damping < 0.0 || !(p.mass > 0.0) || !(p.stiffness > 0.0) || !(p.dt > 0.0) ||
        !(p.max_speed > 0.0) || !(p.max_acceleration > 0.0)) {
      return Status::out_of_range;
    }
    SecondOrderFilter filter;
    filter.parameters_ = p;
    filter.discretise();
    filter.position_ = initial_position;
    filter.velocity_.setZero();
    return filter;
  }

  /// One control period towards `goal` (f̃). non_finite_input (and no change) for NaN/Inf.
  Status step(const Vector& goal) {
    if (!all_finite(goal)) {
      return Status::non_finite_input;
    }
    Vector position = phi_yy_ * position_ + phi_yv_ * velocity_ + gamma_y_ * goal;
    Vector velocity = phi_vy_ * position_ + phi_vv_ * velocity_ + gamma_v_ * goal;
    const Vector change = velocity - velocity_;
    const Scalar change_limit = max_acceleration_ * dt_;
    const Scalar change_squared = change.squaredNorm();
    if (change_squared > change_limit * change_limit) {
      velocity = velocity_ + change * (change_limit / sqrt(change_squared));
      position = position_ + (velocity_ + velocity) * (Scalar(0.5) * dt_);
    }
    const Scalar speed_squared = velocity.squaredNorm();
    if (speed_squared > max_speed_ * max_speed_) {
      velocity = velocity * (max_speed_ / sqrt(speed_squared));
      position = position_ + velocity * dt_;
    } else {
      // Both ends of the step are within the limit, but the exact solution may pass slightly
      // above it in between: hold the step's travel to max_speed·dt as well.
      const Vector travel = position - position_;
      const Scalar limit = max_speed_ * dt_;
      const Scalar travel_squared = travel.squaredNorm();
      if (travel_squared > limit * limit) {
        position = position_ + travel * (limit / sqrt(travel_squared));
      }
    }
    position_ = position;
    velocity_ = velocity;
    return Status::ok;
  }

  /// Jumps the state, e.g. to the measured pose when execution (re)starts.
  Status reset(const Vector& position, const Vector& velocity) {
    if (!all_finite(position) || !all_finite(velocity)) {
      return Status::non_finite_input;
    }
    position_ = position;
    velocity_ = velocity;
    return Status::ok;
  }

  const Vector& position() const { return position_; }
  const Vector& velocity() const { return velocity_; }
  const SecondOrderFilterParameters& parameters() const { return parameters_; }

 private:
  SecondOrderFilter() = default;

  static bool all_finite(const Vector& v) {
    for (int i = 0; i < Dofs; ++i) {
      if (!is_finite(v(i))) {
        return false;
      }
    }
    return true;
  }

  // exp([[A, B], [0, 0]]·dt) = [[Φ, Γ], [0, 1]] for A = [[0, 1], [−β, −α]], B = [0, β]ᵀ, by
  // scaling and squaring with a 16-term Taylor series (the argument is scaled below 1/2).
  void discretise() {
    const double alpha = parameters_.damping / parameters_.mass;
    const double beta = parameters_.stiffness / parameters_.mass;
    Eigen::Matrix3d m;
    m << 0.0, 1.0, 0.0, -beta, -alpha, beta, 0.0, 0.0, 0.0;
    m *= parameters_.dt;
    int squarings = 0;
    double norm = m.cwiseAbs().rowwise().sum().maxCoeff();
    while (norm > 0.5) {
      norm /= 2.0;
      ++squarings;
    }
    m /= std::ldexp(1.0, squarings);
    Eigen::Matrix3d result = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d term = Eigen::Matrix3d::Identity();
    for (int n = 1; n <= 16; ++n) {
      term = term * m / static_cast<double>(n);
      result += term;
    }
    for (int i = 0; i < squarings; ++i) {
      result = result * result;
    }
    phi_yy_ = static_cast<Scalar>(result(0, 0));
    phi_yv_ = static_cast<Scalar>(result(0, 1));
    phi_vy_ = static_cast<Scalar>(result(1, 0));
    phi_vv_ = static_cast<Scalar>(result(1, 1));
    gamma_y_ = static_cast<Scalar>(result(0, 2));
    gamma_v_ = static_cast<Scalar>(result(1, 2));
    max_speed_ = static_cast<Scalar>(parameters_.max_speed);
    max_acceleration_ = static_cast<Scalar>(parameters_.max_acceleration);
    dt_ = static_cast<Scalar>(parameters_.dt);
  }

  SecondOrderFilterParameters parameters_{};
  Scalar phi_yy_{}, phi_yv_{}, phi_vy_{}, phi_vv_{}, gamma_y_{}, gamma_v_{};
  Scalar max_speed_{};
  Scalar max_acceleration_{};
  Scalar dt_{};
  Vector position_ = Vector::Zero();
  Vector velocity_ = Vector::Zero();
};

}  // namespace wiper
