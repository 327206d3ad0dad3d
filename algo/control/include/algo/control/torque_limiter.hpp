#pragma once

#include <Eigen/Core>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// What the last limit() did to the requested torque.
struct TorqueLimitReport {
  bool magnitude_limited = false;  ///< some |τᵢ| was above τmax,ᵢ
  bool rate_limited = false;       ///< some |Δτᵢ| was above the step limit
};

/// How the rate limit takes a step larger than Δτmax.
enum class RateLimit : std::uint8_t {
  /// Each joint clipped to Δτmax on its own: each reaches what it asks (its weight, in HOLD and
  /// TEACH) as fast as allowed, whatever the others ask.
  per_joint,
  /// The step scaled as a whole (every joint by the same fraction, the one its largest joint
  /// allows), so a limited torque still points the way the law asked. Clipped joint by joint,
  /// a crossing's fast change reached the arm as a wrench the law never asked for, which on a
  /// steep surface lifted the tool off it (EXECUTE).
  keep_direction,
};

/// The last safety stage before the bus: |τᵢ| <= τmax,ᵢ, then |τᵢ − τᵢ,prev| <= Δτmax per cycle
/// relative to its own last output (Franka's 1 N·m per 1 ms; notes §1.5), so a controller
/// starts from τ = 0 and ramps, and no mode switch or set-point jump can step the torque. A
/// non-finite request is refused and the output stays where it was.
template <typename Scalar, int Joints>
class TorqueLimiter {
 public:
  using Vector = Eigen::Matrix<Scalar, Joints, 1>;

  /// non_finite_input for NaN/Inf, out_of_range for a limit <= 0.
  static Result<TorqueLimiter> create(const Vector& torque_max_nm, Scalar step_max_nm) {
    if (!torque_max_nm.allFinite() || !is_finite(step_max_nm)) {
      return Status::non_finite_input;
    }
    if (!(torque_max_nm.minCoeff() > Scalar(0)) || !(step_max_nm > Scalar(0))) {
      return Status::out_of_range;
    }
    TorqueLimiter limiter;
    limiter.torque_max_ = torque_max_nm;
    limiter.step_max_ = step_max_nm;
    return limiter;
  }

  /// Limits `requested` into the output. non_finite_input (output unchanged) for NaN/Inf.
  Status limit(const Vector& requested, TorqueLimitReport& report,
               RateLimit rate_limit = RateLimit::per_joint) {
    if (!requested.allFinite()) {
      return Status::non_finite_input;
    }
    report = {};
    Vector tau = requested;
    for (int i = 0; i < Joints; ++i) {
      if (tau(i) > torque_max_(i) || tau(i) < -torque_max_(i)) {
        tau(i) = tau(i) > Scalar(0) ? torque_max_(i) : -torque_max_(i);
        report.magnitude_limited = true;
      }
    }
    if (rate_limit == RateLimit::per_joint) {
      for (int i = 0; i < Joints; ++i) {
        const Scalar low = output_(i) - step_max_;
        const Scalar high = output_(i) + step_max_;
        if (tau(i) > high || tau(i) < low) {
          tau(i) = tau(i) > high ? high : low;
          report.rate_limited = true;
        }
      }
      output_ = tau;
      return Status::ok;
    }
    const Vector step = tau - output_;
    const Scalar largest = step.cwiseAbs().maxCoeff();
    if (largest > step_max_) {
      output_ += step * (step_max_ / largest);
      report.rate_limited = true;
    } else {
      output_ = tau;
    }
    return Status::ok;
  }

  /// Restarts the ramp from what the joints actually apply (after a hold, or torque off: 0).
  /// non_finite_input (nothing changes) for NaN/Inf.
  Status restart_from(const Vector& applied) {
    if (!applied.allFinite()) {
      return Status::non_finite_input;
    }
    output_ = applied;
    return Status::ok;
  }

  const Vector& output() const { return output_; }
  Scalar step_max() const { return step_max_; }
  const Vector& torque_max() const { return torque_max_; }

 private:
  TorqueLimiter() = default;

  Vector torque_max_ = Vector::Ones();
  Scalar step_max_ = Scalar(1);
  Vector output_ = Vector::Zero();
};

}  // namespace wiper
