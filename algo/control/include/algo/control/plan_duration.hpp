#pragma once

#include <cstddef>
#include <span>

#include "algo/control/execution_plan.hpp"
#include "algo/core/point2.hpp"
#include "algo/core/result.hpp"
#include "algo/primitives/phase_oscillator.hpp"
#include "algo/primitives/second_order_filter.hpp"
#include "algo/primitives/trajectory_generator.hpp"

namespace wiper {

/// What a plan's execution takes, in seconds, by part (PlanDurationEstimator).
struct PlanDuration {
  double strokes_s = 0.0;    ///< one running period per copy
  double transits_s = 0.0;   ///< the executor's transits: waypoint paths at the transit speed
  double crossings_s = 0.0;  ///< the filter's crossings between copies, the phase braked
  double total_s() const { return strokes_s + transits_s + crossings_s; }
};

/// Estimates, ahead, how long PlanExecutor takes over a plan (§III-C), for an arm that follows
/// the set-point exactly: each copy is one period at the running period (the taught one or
/// longer: PlanExecutor::period_within_limits); a transition with waypoints (and the one into
/// the first copy, from where the tool starts) is the executor's own set-point at the transit
/// speed; a transition without is the filter (Eqs. (8)-(9)) carrying the set-point from one
/// copy's start to the next's within its speed and acceleration limits while Eq. (4) brakes
/// the phase by |f̃ − ỹ| (the filter's lag discounted, as the generator does): the time that
/// crossing costs is ∫(1 − braking) dt, simulated on the jump's line from rest. Not counted:
/// the stroke's speed at the wrap (the crossing starts from rest here), the brief braking as a
/// stroke starts from rest after a transit, and the arm's own tracking error (Eq. (4) barely
/// brakes below 1/α_φ). Allocation-free; O(copies + waypoints + the crossings' steps).
template <typename Scalar>
class PlanDurationEstimator {
 public:
  using Point = Point2<Scalar>;

  /// running_period_s > 0 and finite; the generator's filter and oscillator (its braking gain
  /// and order; the step is set from the period) and the transit speed, as the plan will be
  /// executed. out_of_range / non_finite_input otherwise (the filter's and oscillator's own
  /// checks included).
  static Result<PlanDurationEstimator> create(
      Scalar running_period_s, const TrajectoryGeneratorParameters<Scalar>& generator,
      const ExecutionLimits<Scalar>& limits = {}) {
    if (!is_finite(running_period_s) || !is_finite(limits.transit_speed_m_s)) {
      return Status::non_finite_input;
    }
    if (!(running_period_s > Scalar(0)) || !(limits.transit_speed_m_s > Scalar(0))) {
      return Status::out_of_range;
    }
    PhaseOscillatorParameters<Scalar> oscillator = generator.oscillator;
    oscillator.step = static_cast<Scalar>(generator.filter.dt) / running_period_s;
    Result<PhaseOscillator<Scalar>> brake = PhaseOscillator<Scalar>::create(oscillator);
    WIPER_TRY(brake.status());
    Result<SecondOrderFilter<Scalar, 1>> filter = SecondOrderFilter<Scalar, 1>::create(
        generator.filter, SecondOrderFilter<Scalar, 1>::Vector::Zero());
    WIPER_TRY(filter.status());
    return PlanDurationEstimator(running_period_s, brake.value(), filter.value(), limits);
  }

  /// The tool starts at `from` (where the executor is started). Clears what was added.
  Status begin(const Point& from) {
    if (!from.allFinite()) {
      return Status::non_finite_input;
    }
    duration_ = {};
    at_ = from;
    begun_ = true;
    copies_ = 0;
    return Status::ok;
  }

  /// The next copy in execution order: the waypoints into it (`via`) and its entry point (where
  /// its stroke starts and ends). The first copy is entered by a transit, as is any with
  /// waypoints; the others by the filter. invalid_state before begin(); non_finite_input.
  Status add_copy(std::span<const Point> via, const Point& entry) {
    WIPER_TRY(check(via, entry));
    if (copies_ == 0 || !via.empty()) {
      duration_.transits_s += transit_s(via, entry);
    } else {
      duration_.crossings_s += crossing_s((entry - at_).norm());
    }
    duration_.strokes_s += static_cast<double>(period_s_);
    at_ = entry;
    ++copies_;
    return Status::ok;
  }

  /// The transit after the last copy to the plan's end point through `via`.
  Status add_end(std::span<const Point> via, const Point& end) {
    WIPER_TRY(check(via, end));
    duration_.transits_s += transit_s(via, end);
    at_ = end;
    return Status::ok;
  }

  const PlanDuration& duration() const { return duration_; }

 private:
  // The crossing's cost for a jump of `distance` metres >= 0 (what add_copy adds without
  // waypoints): the filter from rest, Eq. (4)'s braking integrated until it lets go.
  double crossing_s(Scalar distance) {
    using Vector = typename SecondOrderFilter<Scalar, 1>::Vector;
    (void)filter_.reset(Vector::Zero(), Vector::Zero());
    const Vector goal = Vector::Constant(distance);
    const auto lag =
        static_cast<Scalar>(filter_.parameters().damping / filter_.parameters().stiffness);
    const auto dt = static_cast<Scalar>(filter_.parameters().dt);
    // Over when Eq. (4) no longer holds the phase (a millionth of its speed): the filter is
    // stable and speed-limited, so that is within d / max_speed and a few time constants;
    // 10 s more bound the loop.
    const auto steps = static_cast<std::size_t>(
        (static_cast<double>(distance) / filter_.parameters().max_speed + 10.0) /
        filter_.parameters().dt);
    double cost = 0.0;
    for (std::size_t k = 0; k < steps; ++k) {
      const Scalar error = distance - filter_.position()(0) - lag * filter_.velocity()(0);
      const Scalar held = Scalar(1) - brake_.braking_factor(error < Scalar(0) ? -error : error);
      if (held < Scalar(1e-6)) {
        break;
      }
      cost += static_cast<double>(held * dt);
      (void)filter_.step(goal);
    }
    return cost;
  }

  PlanDurationEstimator(Scalar period_s, const PhaseOscillator<Scalar>& brake,
                        const SecondOrderFilter<Scalar, 1>& filter,
                        const ExecutionLimits<Scalar>& limits)
      : period_s_(period_s), brake_(brake), filter_(filter), limits_(limits) {}

  Status check(std::span<const Point> via, const Point& to) const {
    if (!begun_) {
      return Status::invalid_state;
    }
    if (!to.allFinite()) {
      return Status::non_finite_input;
    }
    for (const Point& p : via) {
      if (!p.allFinite()) {
        return Status::non_finite_input;
      }
    }
    return Status::ok;
  }

  double transit_s(std::span<const Point> via, const Point& to) const {
    double length = 0.0;
    Point from = at_;
    for (const Point& p : via) {
      length += static_cast<double>((p - from).norm());
      from = p;
    }
    length += static_cast<double>((to - from).norm());
    return length / static_cast<double>(limits_.transit_speed_m_s);
  }

  Scalar period_s_;
  PhaseOscillator<Scalar> brake_;
  SecondOrderFilter<Scalar, 1> filter_;
  ExecutionLimits<Scalar> limits_;
  PlanDuration duration_{};
  Point at_ = Point::Zero();
  bool begun_ = false;
  std::size_t copies_ = 0;
};

/// The estimate for a prepared plan executed from copy `first_copy` with the tool at `from`:
/// PlanExecutor over `plan` as it will run (its generator's parameters, limits and end).
/// Errors as PlanDurationEstimator's; empty_input for a plan not prepared, out_of_range for a
/// first copy past the last.
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
Result<PlanDuration> estimate_plan_duration(
    const ExecutionPlan<Scalar, MaxKernels, MaxCopies, MaxVia>& plan, const Point2<Scalar>& from,
    std::size_t first_copy = 0) {
  if (plan.empty()) {
    return Status::empty_input;
  }
  if (first_copy >= plan.size()) {
    return Status::out_of_range;
  }
  const TrajectoryGeneratorParameters<Scalar>& parameters = plan.parameters();
  const auto period_s = static_cast<Scalar>(parameters.filter.dt) / parameters.oscillator.step;
  Result<PlanDurationEstimator<Scalar>> estimator =
      PlanDurationEstimator<Scalar>::create(period_s, parameters, plan.limits());
  WIPER_TRY(estimator.status());
  WIPER_TRY(estimator->begin(from));
  for (std::size_t i = first_copy; i < plan.size(); ++i) {
    const ExecutionCopy<Scalar>& copy = plan.copy(i);
    WIPER_TRY(estimator->add_copy(plan.via(copy.first_via, copy.via_count), plan.entry_point(i)));
  }
  if (plan.end().enabled) {
    WIPER_TRY(
        estimator->add_end(plan.via(plan.end().first_via, plan.end().via_count), plan.end().point));
  }
  return estimator->duration();
}

}  // namespace wiper
