#pragma once

#include <Eigen/Core>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// What the observer needs of the arm's pose, from the damping's design (a few milliseconds
/// old: J and M(q) change slowly): the normal force's row of the wrench map and that row times
/// M(q).
template <typename Scalar, int Joints>
struct ContactForceRows {
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;
  /// r with F_n = r·τ_ext: nᵀ·S·(J·Jᵀ)⁻¹·J, S the wrench's force rows, so that a joint torque
  /// J ᵀ·F from a force F at the tool gives back its normal part n·F.
  Vector force = Vector::Zero();
  /// M(q)·r: q̈'s share of F_n through the arm's inertia.
  Vector inertia = Vector::Zero();
};

/// The table's push on the tool along the normal, estimated from the link-side joint torque
/// sensors (no force sensor): the external torque τ_ext = M(q)·q̈ + c(q, q̇)·q̇ + g(q) − τ_J
/// (the rigid-body model's balance; De Luca et al. 2003's disturbance observer in its filtered
/// form) taken to the tool's normal by the rows above, F̂_n = r·τ_ext, through a first-order
/// filter of time constant T. q̈ is never differentiated on its own: the filtered q̈ is
/// (q̇ − q̇_f)/T with q̇_f the filtered q̇, exactly the discrete filter of the backward
/// difference. The joint friction sits before the sensors, so it does not enter; the estimate
/// is as good as the dynamic model (a payload or gravity error shows as an offset).
/// Allocation-free; a few dozen multiply-adds a tick.
template <typename Scalar, int Joints>
class ContactForceObserver {
 public:
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;
  using Rows = ContactForceRows<Scalar, Joints>;

  /// out_of_range unless 0 < dt <= T; non_finite_input for NaN/Inf.
  static Result<ContactForceObserver> create(Scalar time_constant_s, Scalar dt_s) {
    if (!is_finite(time_constant_s) || !is_finite(dt_s)) {
      return Status::non_finite_input;
    }
    if (!(dt_s > Scalar(0)) || !(time_constant_s >= dt_s)) {
      return Status::out_of_range;
    }
    return ContactForceObserver(time_constant_s, dt_s);
  }

  /// Forgets the past: the next update() starts the filters on its own measurement.
  void restart() { primed_ = false; }

  /// One tick from the measured q̇, the bias c(q, q̇)·q̇ + g(q) at this q and the sensed
  /// torque; returns F̂_n (N, positive when the table pushes the tool away from it). Inputs are
  /// not checked (the 1 kHz path; the law checks q̇ and the bias): a NaN shows as a NaN.
  Scalar update(const Rows& rows, const Vector& qd, const Vector& bias, const Vector& sensed) {
    const Scalar balance = rows.force.dot(bias - sensed);
    if (!primed_) {
      velocity_filtered_ = qd;
      balance_filtered_ = balance;
      primed_ = true;
    }
    // (q̇ − q̇_f)/T is this tick's filtered q̈; q̇_f then moves on by dt of it, the same
    // first-order step as the balance's.
    const Vector acceleration = (qd - velocity_filtered_) / time_constant_;
    velocity_filtered_ += alpha_ * (qd - velocity_filtered_);
    balance_filtered_ += alpha_ * (balance - balance_filtered_);
    return rows.inertia.dot(acceleration) + balance_filtered_;
  }

 private:
  ContactForceObserver(Scalar time_constant_s, Scalar dt_s)
      : time_constant_(time_constant_s), alpha_(dt_s / time_constant_s) {}

  Scalar time_constant_;
  Scalar alpha_;  // dt / T
  Vector velocity_filtered_ = Vector::Zero();
  Scalar balance_filtered_ = Scalar(0);
  bool primed_ = false;
};

}  // namespace wiper
