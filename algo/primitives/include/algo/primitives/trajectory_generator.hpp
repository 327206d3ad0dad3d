#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/primitives/kernel_model.hpp"
#include "algo/primitives/phase_oscillator.hpp"
#include "algo/primitives/planar_transform.hpp"
#include "algo/primitives/second_order_filter.hpp"

namespace wiper {

/// Everything the generator is tuned by.
template <typename Scalar>
struct TrajectoryGeneratorParameters {
  PhaseOscillatorParameters<Scalar> oscillator;
  SecondOrderFilterParameters filter;
};

/// Where in its period a copy's stroke begins and which way it runs: the models are evaluated
/// at ψ = entry + φ (forward) or entry − φ (reversed), mod 1, where φ is the oscillator's
/// phase. One oscillator period is then one whole period of the stroke from its entry point, and
/// a reversed stroke traces the same closed path backwards (the ordering's choice, §III-B's
/// "start/end points and directions" left open by the paper).
template <typename Scalar>
struct StrokeEntry {
  Scalar phase = Scalar(0);  ///< in [0, 1)
  bool reversed = false;

  /// non_finite_input / out_of_range for an entry phase outside [0, 1).
  Status validate() const {
    if (!is_finite(phase)) {
      return Status::non_finite_input;
    }
    return phase >= Scalar(0) && phase < Scalar(1) ? Status::ok : Status::out_of_range;
  }

  /// ψ for the oscillator's φ in [0, 1).
  Scalar model_phase(Scalar oscillator_phase) const {
    Scalar psi = reversed ? phase - oscillator_phase : phase + oscillator_phase;
    if (psi < Scalar(0)) {
      psi = psi + Scalar(1);
    } else if (!(psi < Scalar(1))) {
      psi = psi - Scalar(1);
    }
    return psi < Scalar(1) && psi >= Scalar(0) ? psi : Scalar(0);  // rounding at exactly 1
  }
};

/// One control period of the generator.
template <typename Scalar, int Dofs>
struct GeneratorStep {
  Eigen::Matrix<Scalar, Dofs, 1> desired;   ///< y: the filtered set-point to command
  Eigen::Matrix<Scalar, Dofs, 1> velocity;  ///< ẏ
  Eigen::Matrix<Scalar, Dofs, 1> goal;      ///< f̃ = H·f(φ), Eq. (7), before the filter
  Scalar phase;                             ///< φ in [0, 1): the oscillator's, from the entry
  Scalar braking;                           ///< Eq. (4)'s factor this step
  bool wrapped;                             ///< the phase restarted (H may change here)
  bool transform_switched;                  ///< a queued H took effect this step
};

/// The trajectory generator of Fig. 3: one central phase oscillator drives one kernel model
/// per degree of freedom; the models' output is placed on the table by H (Eq. (7)) and
/// smoothed by the second-order filter (Eqs. (8)-(9)). The tracking error that brakes the
/// oscillator is |f̃ − ỹ|, desired against measured, as the paper's footnote 1 chooses: after an
/// H switch the phase waits until the arm has reached the next copy.
template <typename Scalar, int Dofs, std::size_t MaxKernels>
class TrajectoryGenerator {
 public:
  using Vector = Eigen::Matrix<Scalar, Dofs, 1>;
  using Model = KernelModel<Scalar, MaxKernels>;
  using Models = std::array<Model, static_cast<std::size_t>(Dofs)>;

  /// Starts at `initial_phase` with the filter at rest at `start` (the arm's measured
  /// position). Errors from the oscillator and filter parameters pass through; empty_input if
  /// a model has no kernels.
  static Result<TrajectoryGenerator> create(const Models& models,
                                            const TrajectoryGeneratorParameters<Scalar>& parameters,
                                            const PlanarTransform<Scalar>& transform,
                                            const Vector& start, Scalar initial_phase = Scalar(0)) {
    for (const Model& model : models) {
      if (model.size() == 0) {
        return Status::empty_input;
      }
    }
    Result<PhaseOscillator<Scalar>> oscillator =
        PhaseOscillator<Scalar>::create(parameters.oscillator, initial_phase);
    if (!oscillator.ok()) {
      return oscillator.status();
    }
    Result<SecondOrderFilter<Scalar, Dofs>> filter =
        SecondOrderFilter<Scalar, Dofs>::create(parameters.filter, start);
    if (!filter.ok()) {
      return filter.status();
    }
    return TrajectoryGenerator(models, oscillator.value(), filter.value(), transform);
  }

  /// One control period: brake by |f̃ − ỹ|, advance φ, switch to a queued H at a wrap, evaluate
  /// the models, transform, filter. non_finite_input (and nothing changes) for a NaN/Inf
  /// measurement.
  ///
  /// With the arm's measured velocity given, ỹ is taken where the arm will be after the
  /// filter's lag d/k (ỹ + (d/k)·ẏ_measured): a set-point that follows a moving f̃ trails it by
  /// (d/k)·ẏ, which is not a tracking error and should not brake a fast stroke; a held arm
  /// (a push) or one crossing to the next copy still sees the whole distance.
  Result<GeneratorStep<Scalar, Dofs>> step(const Vector& measured,
                                           const Vector& measured_velocity = Vector::Zero()) {
    for (int i = 0; i < Dofs; ++i) {
      if (!is_finite(measured(i)) || !is_finite(measured_velocity(i))) {
        return Status::non_finite_input;
      }
    }
    const Scalar error = sqrt((goal_ - measured - lag_ * measured_velocity).squaredNorm());
    Result<PhaseStep<Scalar>> phase = oscillator_.step(error);
    if (!phase.ok()) {
      return phase.status();  // cannot happen for a finite, non-negative error
    }
    bool switched = false;
    if (phase->wrapped && next_transform_pending_) {
      transform_ = next_transform_;
      entry_ = next_entry_;
      next_transform_pending_ = false;
      switched = true;
    }
    Vector f;
    for (int i = 0; i < Dofs; ++i) {
      const auto dof = static_cast<std::size_t>(i);
      f(i) = models_[dof].evaluate(entry_.model_phase(phase->phase), window_hints_[dof]);
    }
    goal_ = transform_.apply(f);
    const Status filtered = filter_.step(goal_);
    if (filtered != Status::ok) {
      return filtered;  // only if the models produced a non-finite value
    }
    return GeneratorStep<Scalar, Dofs>{
        filter_.position(), filter_.velocity(), goal_,   phase->phase,
        phase->braking,     phase->wrapped,     switched};
  }

  /// Starts over at `start` (the filter at rest there) on phase `initial_phase` under
  /// `transform`, entering the stroke at `entry`, with the models and parameters kept: no
  /// filter discretisation (double precision matrix exponentials, tens of thousands of
  /// instructions without a double FPU), so a plan switches strokes within the 1 ms tick.
  /// non_finite_input / out_of_range (nothing changes) for a NaN/Inf start or a phase outside
  /// [0, 1).
  Status restart(const PlanarTransform<Scalar>& transform, const Vector& start,
                 Scalar initial_phase = Scalar(0), const StrokeEntry<Scalar>& entry = {}) {
    WIPER_TRY(entry.validate());
    Result<PhaseOscillator<Scalar>> oscillator =
        PhaseOscillator<Scalar>::create(oscillator_.parameters(), initial_phase);
    WIPER_TRY(oscillator.status());
    WIPER_TRY(filter_.reset(start, Vector::Zero()));
    oscillator_ = oscillator.value();
    transform_ = transform;
    entry_ = entry;
    next_transform_pending_ = false;
    window_hints_ = {};
    goal_ = goal_at(oscillator_.phase());
    return Status::ok;
  }

  /// Queues H (and the stroke's entry, validated by the caller) for the next wrap (§III-C: the
  /// plan moves to its next copy when the oscillator takes its backward step). A second call
  /// before the wrap replaces the first.
  void set_next_transform(const PlanarTransform<Scalar>& transform,
                          const StrokeEntry<Scalar>& entry = {}) {
    next_transform_ = transform;
    next_entry_ = entry;
    next_transform_pending_ = true;
  }

  bool transform_pending() const { return next_transform_pending_; }
  const PlanarTransform<Scalar>& transform() const { return transform_; }
  const StrokeEntry<Scalar>& entry() const { return entry_; }
  Scalar phase() const { return oscillator_.phase(); }
  const Vector& goal() const { return goal_; }
  const SecondOrderFilter<Scalar, Dofs>& filter() const { return filter_; }

  /// f̃ at the oscillator's phase φ under the current H and entry, without stepping.
  Vector goal_at(Scalar phase) const {
    Vector f;
    const Scalar psi = entry_.model_phase(phase);
    for (int i = 0; i < Dofs; ++i) {
      f(i) = models_[static_cast<std::size_t>(i)].evaluate(psi);
    }
    return transform_.apply(f);
  }

 private:
  TrajectoryGenerator(const Models& models, const PhaseOscillator<Scalar>& oscillator,
                      const SecondOrderFilter<Scalar, Dofs>& filter,
                      const PlanarTransform<Scalar>& transform)
      : models_(models), oscillator_(oscillator), filter_(filter), transform_(transform) {
    goal_ = goal_at(oscillator_.phase());
    lag_ = static_cast<Scalar>(filter.parameters().damping / filter.parameters().stiffness);
  }

  Models models_;
  PhaseOscillator<Scalar> oscillator_;
  SecondOrderFilter<Scalar, Dofs> filter_;
  PlanarTransform<Scalar> transform_;
  PlanarTransform<Scalar> next_transform_;
  StrokeEntry<Scalar> entry_{};
  StrokeEntry<Scalar> next_entry_{};
  bool next_transform_pending_ = false;
  Vector goal_ = Vector::Zero();
  Scalar lag_ = Scalar(0);  // d/k of the filter: how far behind a moving f̃ the set-point runs
  std::array<std::size_t, static_cast<std::size_t>(Dofs)> window_hints_{};  // see evaluate()
};

}  // namespace wiper
