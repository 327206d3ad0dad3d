#pragma once

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// The outer force loop's tuning (ImpedanceParameters::force_loop). Zero gains: the pressing
/// force is fed forward alone, as the paper's controller does.
template <typename Scalar>
struct NormalForceLoopGains {
  Scalar proportional = Scalar(0);    ///< N per N of error
  Scalar integral_per_s = Scalar(0);  ///< N per N·s of error
  /// The most the loop adds to or takes from the set-point, as a fraction of it; the integral
  /// stops there (no wind-up), and the output reports it.
  Scalar correction_max = Scalar(0.5);
  /// In contact (the loop acts) while the estimate is at least this fraction of the set-point;
  /// off the table the correction holds its last integral.
  Scalar contact_fraction = Scalar(0.2);

  /// non_finite_input for NaN/Inf; out_of_range for a negative value or fractions beyond 1.
  Status validate() const {
    if (!is_finite(proportional) || !is_finite(integral_per_s) || !is_finite(correction_max) ||
        !is_finite(contact_fraction)) {
      return Status::non_finite_input;
    }
    if (proportional < Scalar(0) || integral_per_s < Scalar(0) || correction_max < Scalar(0) ||
        correction_max > Scalar(1) || contact_fraction < Scalar(0) ||
        contact_fraction > Scalar(1)) {
      return Status::out_of_range;
    }
    return Status::ok;
  }
};

/// What the loop did this tick.
template <typename Scalar>
struct NormalForceCorrection {
  Scalar force_n = Scalar(0);  ///< added to the set-point (negative: less pressing)
  bool in_contact = false;     ///< the loop acted
  bool saturated = false;      ///< the correction reached its bound
};

/// A PI loop on the estimated normal force (ContactForceObserver) around the impedance
/// controller's fed-forward pressing force: F = F_d + k_P·(F_d − F̂_n) + k_I·∫(F_d − F̂_n) dt,
/// within ±correction_max·F_d. Along the normal the impedance has no stiffness, only damping,
/// so the contact force follows the command nearly statically and the loop's work is to cancel
/// what the arm's coupled dynamics press or lift in the crossings (a PI after the observer's
/// lag). Allocation-free.
template <typename Scalar>
class NormalForceLoop {
 public:
  /// The gains' errors (validate()); out_of_range for dt <= 0.
  static Result<NormalForceLoop> create(const NormalForceLoopGains<Scalar>& gains, Scalar dt_s) {
    WIPER_TRY(gains.validate());
    if (!is_finite(dt_s)) {
      return Status::non_finite_input;
    }
    if (!(dt_s > Scalar(0))) {
      return Status::out_of_range;
    }
    return NormalForceLoop(gains, dt_s);
  }

  /// Drops the integral (EXECUTE left: the next contact starts from the set-point).
  void restart() { integral_ = Scalar(0); }

  /// One tick for the set-point `target` and the estimate; a set-point of zero or less gives
  /// no correction and drops the integral.
  NormalForceCorrection<Scalar> update(Scalar target, Scalar estimate) {
    NormalForceCorrection<Scalar> out;
    if (!(target > Scalar(0))) {
      integral_ = Scalar(0);
      return out;
    }
    const Scalar bound = gains_.correction_max * target;
    out.in_contact = estimate >= gains_.contact_fraction * target;
    if (out.in_contact) {
      const Scalar error = target - estimate;
      integral_ += gains_.integral_per_s * error * dt_;
      out.saturated = limit(integral_, bound);
      out.force_n = gains_.proportional * error + integral_;
    } else {
      out.force_n = integral_;
    }
    out.saturated = limit(out.force_n, bound) || out.saturated;
    return out;
  }

  Scalar integral() const { return integral_; }

 private:
  NormalForceLoop(const NormalForceLoopGains<Scalar>& gains, Scalar dt_s)
      : gains_(gains), dt_(dt_s) {}

  static bool limit(Scalar& value, Scalar bound) {
    if (value > bound) {
      value = bound;
      return true;
    }
    if (value < -bound) {
      value = -bound;
      return true;
    }
    return false;
  }

  NormalForceLoopGains<Scalar> gains_;
  Scalar dt_;
  Scalar integral_ = Scalar(0);
};

}  // namespace wiper
