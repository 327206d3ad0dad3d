#pragma once

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// Parameters of the sawtooth phase oscillator, Eqs. (4)-(5).
template <typename Scalar>
struct PhaseOscillatorParameters {
  /// m: phase advance per control step when tracking is perfect, i.e. dt / period; in (0, 1).
  Scalar step{};
  /// α_φ [1/m]: tracking errors well below 1/α_φ barely brake (the "low reaction zone").
  /// Default 60 /m with k_φ = 8, a sharp knee at 1.7 cm: a 5 mm tracking error costs 0.07 % of
  /// the speed, 1 cm 1.7 %, 1.7 cm half, and a push that holds the arm 4 cm off leaves 0.1 %.
  /// (The generator discounts the filter's own lag when given the arm's velocity; without it a
  /// fast stroke's 1-2 cm lag would brake, and 40 /m, knee 2.5 cm, is the safer choice.)
  Scalar braking_gain = Scalar(60);
  /// k_φ: the order of the braking effect, an integer >= 1 (the paper asks k_φ > 1).
  int braking_order = 8;
};

/// One step of the oscillator.
template <typename Scalar>
struct PhaseStep {
  Scalar phase;    ///< φ in [0, 1) after the step
  Scalar braking;  ///< 1 / (1 + (α_φ·e)^k_φ) in [0, 1]: the fraction of m that was taken
  bool wrapped;    ///< φ passed 1 and restarted at the bottom: Eq. (5)'s "backward step"
};

/// The paper's sawtooth oscillator (Eqs. (4)-(5)): the phase advances by m scaled down by the
/// tracking error, so it halts at once when the arm is held (Fig. 2 b).
template <typename Scalar>
class PhaseOscillator {
 public:
  /// out_of_range unless 0 < m < 1, α_φ >= 0, 1 <= k_φ <= 16 and 0 <= initial_phase < 1;
  /// non_finite_input for NaN/Inf.
  static Result<PhaseOscillator> create(const PhaseOscillatorParameters<Scalar>& parameters,
                                        Scalar initial_phase = Scalar(0)) {
    if (!is_finite(parameters.step) || !is_finite(parameters.braking_gain) ||
        !is_finite(initial_phase)) {
      return Status::non_finite_input;
    }
    if (!(parameters.step > Scalar(0) && parameters.step < Scalar(1)) ||
        parameters.braking_gain < Scalar(0) || parameters.braking_order < 1 ||
        parameters.braking_order > 16 || initial_phase < Scalar(0) ||
        !(initial_phase < Scalar(1))) {
      return Status::out_of_range;
    }
    return PhaseOscillator(parameters, initial_phase);
  }

  /// Eq. (4)-(5) with e = |f̃ − ỹ| (desired minus measured position, metres). e = +inf is the
  /// full stop signal. A NaN or negative error is refused (non_finite_input / out_of_range)
  /// and the phase does not move.
  Result<PhaseStep<Scalar>> step(Scalar tracking_error) {
    if (is_nan(tracking_error)) {
      return Status::non_finite_input;
    }
    if (tracking_error < Scalar(0)) {
      return Status::out_of_range;
    }
    const Scalar braking = braking_factor(tracking_error);
    Scalar next = phase_ + parameters_.step * braking;  // Eq. (4)
    bool wrapped = false;
    if (!(next < Scalar(1))) {  // Eq. (5)
      next = next - Scalar(1);
      wrapped = true;
    }
    phase_ = next;
    return PhaseStep<Scalar>{phase_, braking, wrapped};
  }

  /// 1 / (1 + (α_φ·e)^k_φ); 0 for e = +inf.
  Scalar braking_factor(Scalar tracking_error) const {
    if (is_positive_infinity(tracking_error)) {
      return Scalar(0);
    }
    const Scalar scaled = parameters_.braking_gain * tracking_error;
    return Scalar(1) / (Scalar(1) + integer_power(scaled, parameters_.braking_order));
  }

  Scalar phase() const { return phase_; }
  const PhaseOscillatorParameters<Scalar>& parameters() const { return parameters_; }

 private:
  PhaseOscillator(const PhaseOscillatorParameters<Scalar>& parameters, Scalar initial_phase)
      : parameters_(parameters), phase_(initial_phase) {}

  PhaseOscillatorParameters<Scalar> parameters_;
  Scalar phase_;
};

}  // namespace wiper
