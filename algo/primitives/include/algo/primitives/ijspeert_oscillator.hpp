#pragma once

#include <cmath>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// Parameters of the limit-cycle oscillator of Ijspeert et al. [9], Eqs. (1)-(2).
template <typename Scalar>
struct IjspeertParameters {
  Scalar target_energy = Scalar(0.5);            ///< E₀
  Scalar convergence_rate = Scalar(10);          ///< μ
  Scalar frequency = Scalar(6.283185307179586);  ///< k [rad/s]: the period is 2π/k
  Scalar error_gain = Scalar(200);               ///< α_u [1/m²]
  Scalar dt = Scalar(0.001);                     ///< integration step [s]
};

/// The oscillator the paper compares against (Eqs. (1)-(3)), kept as a reference. Reading
/// Eq. (2) as u̇ = z·[1 + α_u(ỹ − y)²]⁻¹ (the printed "− 1" is the inverse's exponent): a
/// large error drives u̇ to zero. Integrated with classical Runge-Kutta, the error held over
/// a step. Not for the 1 kHz path on a board (it needs atan2); see PhaseOscillator.
template <typename Scalar>
class IjspeertOscillator {
 public:
  /// out_of_range unless E₀, μ, k, dt > 0 and α_u >= 0; non_finite_input for NaN/Inf.
  static Result<IjspeertOscillator> create(const IjspeertParameters<Scalar>& parameters, Scalar z0,
                                           Scalar u0) {
    const IjspeertParameters<Scalar>& p = parameters;
    if (!is_finite(p.target_energy) || !is_finite(p.convergence_rate) || !is_finite(p.frequency) ||
        !is_finite(p.error_gain) || !is_finite(p.dt) || !is_finite(z0) || !is_finite(u0)) {
      return Status::non_finite_input;
    }
    if (!(p.target_energy > Scalar(0)) || !(p.convergence_rate > Scalar(0)) ||
        !(p.frequency > Scalar(0)) || p.error_gain < Scalar(0) || !(p.dt > Scalar(0))) {
      return Status::out_of_range;
    }
    return IjspeertOscillator(parameters, z0, u0);
  }

  /// Advances by dt with position error ỹ − y (metres; +inf = full stop). NaN is refused.
  Status step(Scalar position_error) {
    if (is_nan(position_error)) {
      return Status::non_finite_input;
    }
    // u̇'s factor 1/(1 + α_u e²), 0 for an infinite error.
    const Scalar coupling =
        is_finite(position_error)
            ? Scalar(1) / (Scalar(1) + parameters_.error_gain * position_error * position_error)
            : Scalar(0);
    const Scalar dt = parameters_.dt;
    const Derivative k1 = derivative(z_, u_, coupling);
    const Derivative k2 = derivative(z_ + dt / 2 * k1.dz, u_ + dt / 2 * k1.du, coupling);
    const Derivative k3 = derivative(z_ + dt / 2 * k2.dz, u_ + dt / 2 * k2.du, coupling);
    const Derivative k4 = derivative(z_ + dt * k3.dz, u_ + dt * k3.du, coupling);
    z_ = z_ + dt / 6 * (k1.dz + 2 * k2.dz + 2 * k3.dz + k4.dz);
    u_ = u_ + dt / 6 * (k1.du + 2 * k2.du + 2 * k3.du + k4.du);
    return Status::ok;
  }

  /// E(u, z) = z²/2 + k²u²/2.
  Scalar energy() const {
    const Scalar k = parameters_.frequency;
    return z_ * z_ / 2 + k * k * u_ * u_ / 2;
  }

  /// Eq. (3), φ = atan2(z, k·u), mapped to [0, 1). With u̇ = z, ż = −k²u the angle decreases
  /// with time, so the sign is flipped to make φ increase like the sawtooth oscillator's.
  Scalar phase() const {
    constexpr double kTwoPi = 6.283185307179586;
    double turns =
        -std::atan2(static_cast<double>(z_), static_cast<double>(parameters_.frequency * u_)) /
        kTwoPi;
    if (turns < 0.0) {
      turns += 1.0;
    }
    return static_cast<Scalar>(turns < 1.0 ? turns : 0.0);
  }

  Scalar z() const { return z_; }
  Scalar u() const { return u_; }

 private:
  struct Derivative {
    Scalar dz;
    Scalar du;
  };

  IjspeertOscillator(const IjspeertParameters<Scalar>& parameters, Scalar z0, Scalar u0)
      : parameters_(parameters), z_(z0), u_(u0) {}

  Derivative derivative(Scalar z, Scalar u, Scalar coupling) const {
    const Scalar k = parameters_.frequency;
    const Scalar energy = z * z / 2 + k * k * u * u / 2;
    const Scalar e0 = parameters_.target_energy;
    // Eq. (1): ż = −(μ/E₀)(E − E₀)z − k²u;  Eq. (2): u̇ = z / (1 + α_u e²)
    return {-(parameters_.convergence_rate / e0) * (energy - e0) * z - k * k * u, z * coupling};
  }

  IjspeertParameters<Scalar> parameters_;
  Scalar z_;
  Scalar u_;
};

}  // namespace wiper
