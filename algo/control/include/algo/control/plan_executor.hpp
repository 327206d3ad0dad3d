#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/geometry/convex_hull.hpp"
#include "algo/primitives/phase_oscillator.hpp"
#include "algo/primitives/planar_transform.hpp"
#include "algo/primitives/trajectory_generator.hpp"

namespace wiper {

/// One copy of the plan in execution order: H of Eq. (7) as the world point where the
/// stroke's anchor (its phase-0 point) goes, rotation and scale, and the waypoints of the
/// transition into it (`via[first_via … first_via + via_count)`, around keep-outs).
template <typename Scalar>
struct ExecutionCopy {
  Point2<Scalar> anchor = Point2<Scalar>::Zero();
  Scalar rotation_rad = Scalar(0);
  Scalar scale = Scalar(1);
  std::uint16_t first_via = 0;
  std::uint16_t via_count = 0;
};

enum class ExecutionState : std::uint8_t {
  transit,  ///< following a transition's waypoints to the next copy's start
  stroke,   ///< the generator runs the stroke under this copy's H
  done,     ///< every copy wiped: the set-point rests where the last stroke ended
};

template <typename Scalar>
struct ExecutionStep {
  Point2<Scalar> desired;       ///< set-point in the table plane
  Point2<Scalar> velocity;      ///< its rate
  Point2<Scalar> acceleration;  ///< of the stroke's set-point (zero on transits and when done)
  Scalar phase;                 ///< φ of the current copy (0 in transit)
  Scalar braking;               ///< Eq. (4)'s factor (also on transits)
  std::uint16_t placement;      ///< the copy being wiped or approached
  ExecutionState state;
  bool wrapped;  ///< a period ended this step
};

/// Speed of the executor's own set-point on transits (m/s). The strokes' speed limit is the
/// filter's max_speed (§III-C).
template <typename Scalar>
struct ExecutionLimits {
  Scalar transit_speed_m_s = Scalar(0.15);
};

/// Runs a plan (§III-C): the generator wipes one period per copy; at each phase wrap H switches
/// to the next copy and the filter (Eqs. (8)-(9)) carries the set-point over while the braking
/// (Eq. (4)) holds the phase until the arm has arrived. A transition with waypoints (routed
/// around a keep-out) is followed instead by the executor's own set-point at the transit
/// speed, braked by the same law, and the next copy's stroke starts at rest at its end.
/// Allocation-free: the plan is copied in, the capacities are template parameters.
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
class PlanExecutor {
 public:
  using Generator = TrajectoryGenerator<Scalar, 2, MaxKernels>;
  using Point = Point2<Scalar>;
  using Step = ExecutionStep<Scalar>;

  /// Starts at the measured position: first the transit into copy 0 (through its waypoints).
  /// empty_input for no copies; over_capacity; out_of_range for a via range outside `via`, a
  /// scale <= 0 or a transit speed <= 0; non_finite_input for NaN/Inf; the generator's errors
  /// pass through. Nothing changes on an error.
  Status start(const typename Generator::Models& models,
               const TrajectoryGeneratorParameters<Scalar>& parameters,
               std::span<const ExecutionCopy<Scalar>> copies, std::span<const Point> via,
               const Point& stroke_anchor, const Point& measured,
               const ExecutionLimits<Scalar>& limits = {}) {
    if (copies.empty()) {
      return Status::empty_input;
    }
    if (copies.size() > MaxCopies || via.size() > MaxVia) {
      return Status::over_capacity;
    }
    if (!stroke_anchor.allFinite() || !measured.allFinite() ||
        !is_finite(limits.transit_speed_m_s)) {
      return Status::non_finite_input;
    }
    if (!(limits.transit_speed_m_s > Scalar(0))) {
      return Status::out_of_range;
    }
    for (const Point& p : via) {
      if (!p.allFinite()) {
        return Status::non_finite_input;
      }
    }
    for (const ExecutionCopy<Scalar>& c : copies) {
      Result<PlanarTransform<Scalar>> h = transform_of(c, stroke_anchor);
      if (!h.ok()) {
        return h.status();
      }
      if (static_cast<std::size_t>(c.first_via) + c.via_count > via.size()) {
        return Status::out_of_range;
      }
    }
    Result<Generator> probe =
        Generator::create(models, parameters, PlanarTransform<Scalar>(), measured);
    if (!probe.ok()) {
      return probe.status();
    }
    Result<PhaseOscillator<Scalar>> transit_brake =
        PhaseOscillator<Scalar>::create(parameters.oscillator);
    if (!transit_brake.ok()) {
      return transit_brake.status();
    }
    models_ = models;
    parameters_ = parameters;
    WIPER_TRY(copies_.assign(copies));
    WIPER_TRY(via_.assign(via));
    stroke_anchor_ = stroke_anchor;
    limits_ = limits;
    transit_brake_ = transit_brake.value();
    generator_.reset();
    current_ = 0;
    set_point_ = measured;
    begin_transit(0, measured);
    return Status::ok;
  }

  /// One control period from the measured tool position (and velocity, see
  /// TrajectoryGenerator::step) in the plane. non_finite_input (and nothing changes) for
  /// NaN/Inf; invalid_state before start().
  Result<Step> step(const Point& measured, const Point& measured_velocity = Point::Zero()) {
    if (!measured.allFinite() || !measured_velocity.allFinite()) {
      return Status::non_finite_input;
    }
    if (copies_.empty()) {
      return Status::invalid_state;
    }
    Step out{set_point_, Point::Zero(), Point::Zero(),
             Scalar(0),  Scalar(1),     static_cast<std::uint16_t>(current_),
             state_,     false};
    if (state_ == ExecutionState::transit) {
      out.braking = transit_brake_->braking_factor((set_point_ - measured).norm());
      travelled_ +=
          limits_.transit_speed_m_s * static_cast<Scalar>(parameters_.filter.dt) * out.braking;
      const Point previous = set_point_;
      set_point_ = point_along(travelled_);
      out.desired = set_point_;
      out.velocity = (set_point_ - previous) / static_cast<Scalar>(parameters_.filter.dt);
      if (!(travelled_ < path_length_)) {
        begin_stroke(current_);
      }
      return out;
    }
    if (state_ == ExecutionState::done) {
      return out;
    }
    Result<GeneratorStep<Scalar, 2>> g = generator_->step(measured, measured_velocity);
    if (!g.ok()) {
      return g.status();
    }
    out.phase = g->phase;
    out.braking = g->braking;
    out.wrapped = g->wrapped;
    out.desired = g->desired;
    out.velocity = g->velocity;
    // The filter's velocity is smooth (Eqs. (8)-(9)): its difference is the acceleration,
    // except across a stroke's first step (from rest) and an H switch (the goal jumps).
    if (stroke_steps_ > 0 && !g->transform_switched) {
      out.acceleration =
          (g->velocity - stroke_velocity_) / static_cast<Scalar>(parameters_.filter.dt);
    }
    stroke_velocity_ = g->velocity;
    ++stroke_steps_;
    set_point_ = g->desired;
    if (g->wrapped) {
      finish_period(g->desired);  // this step still belongs to the period that ended
    }
    return out;
  }

  ExecutionState state() const { return state_; }
  std::size_t placement() const { return current_; }
  std::size_t copies() const { return copies_.size(); }
  const Point& set_point() const { return set_point_; }

  /// The period at which a stroke taught with `period_s`, placed at up to `scale_max`, keeps
  /// its set-point speed within `fraction` of the filter's limit (§III-C): the taught period if
  /// it is slow enough, else longer. The limit would otherwise cut the stroke's corners and the
  /// plan's footprints would not be what is wiped. Samples |df/dφ| at 1 000 phases.
  static Scalar period_within_speed_limit(const typename Generator::Models& models, Scalar period_s,
                                          Scalar scale_max, double max_speed,
                                          Scalar fraction = Scalar(0.8)) {
    constexpr int kSamples = 1000;
    Scalar peak = Scalar(0);
    Point previous(models[0].evaluate(Scalar(0)), models[1].evaluate(Scalar(0)));
    for (int i = 1; i <= kSamples; ++i) {
      const Scalar phase = static_cast<Scalar>(i % kSamples) / Scalar(kSamples);
      const Point p(models[0].evaluate(phase), models[1].evaluate(phase));
      const Scalar step = (p - previous).norm() * Scalar(kSamples);  // |df/dφ|
      peak = step > peak ? step : peak;
      previous = p;
    }
    const Scalar speed = peak * scale_max / period_s;
    const Scalar allowed = fraction * static_cast<Scalar>(max_speed);
    return speed > allowed ? period_s * speed / allowed : period_s;
  }

  /// H of Eq. (7) for a copy: the stroke's anchor goes to the copy's anchor.
  static Result<PlanarTransform<Scalar>> transform_of(const ExecutionCopy<Scalar>& copy,
                                                      const Point& stroke_anchor) {
    if (!copy.anchor.allFinite() || !is_finite(copy.rotation_rad) || !is_finite(copy.scale)) {
      return Status::non_finite_input;
    }
    double sine = 0.0;
    double cosine = 0.0;
    sin_cos(static_cast<double>(copy.rotation_rad), sine, cosine);
    const double a = static_cast<double>(copy.scale) * cosine;
    const double b = static_cast<double>(copy.scale) * sine;
    const double ax = static_cast<double>(stroke_anchor.x());
    const double ay = static_cast<double>(stroke_anchor.y());
    return PlanarTransform<Scalar>::create(static_cast<double>(copy.anchor.x()) - (a * ax - b * ay),
                                           static_cast<double>(copy.anchor.y()) - (b * ax + a * ay),
                                           static_cast<double>(copy.rotation_rad),
                                           static_cast<double>(copy.scale));
  }

 private:
  // The period of copy `current_` ended at `end`: the next copy follows by the filter (H was
  // queued and has switched now) or by a transit along its waypoints.
  void finish_period(const Point& end) {
    if (current_ + 1 >= copies_.size()) {
      state_ = ExecutionState::done;
      set_point_ = end;
      return;
    }
    ++current_;
    if (copies_[current_].via_count > 0) {
      begin_transit(current_, end);
    } else {
      queue_next();
    }
  }

  void begin_transit(std::size_t copy, const Point& from) {
    state_ = ExecutionState::transit;
    current_ = copy;
    path_.clear();
    (void)path_.push_back(from);
    const ExecutionCopy<Scalar>& c = copies_[copy];
    for (std::size_t k = 0; k < c.via_count; ++k) {
      (void)path_.push_back(via_[c.first_via + k]);
    }
    (void)path_.push_back(c.anchor);  // the stroke's phase-0 point under this copy's H
    path_length_ = Scalar(0);
    for (std::size_t k = 1; k < path_.size(); ++k) {
      path_length_ += (path_[k] - path_[k - 1]).norm();
    }
    travelled_ = Scalar(0);
    if (!(path_length_ > Scalar(0))) {
      begin_stroke(copy);
    }
  }

  void begin_stroke(std::size_t copy) {
    const PlanarTransform<Scalar> h = transform_of(copies_[copy], stroke_anchor_).value();
    generator_ = Generator::create(models_, parameters_, h, set_point_, Scalar(0)).value();
    state_ = ExecutionState::stroke;
    stroke_steps_ = 0;
    stroke_velocity_ = Point::Zero();
    current_ = copy;
    queue_next();
  }

  void queue_next() {
    const std::size_t next = current_ + 1;
    if (next < copies_.size() && copies_[next].via_count == 0) {
      generator_->set_next_transform(transform_of(copies_[next], stroke_anchor_).value());
    }
  }

  Point point_along(Scalar distance) const {
    for (std::size_t k = 1; k < path_.size(); ++k) {
      const Point segment = path_[k] - path_[k - 1];
      const Scalar length = segment.norm();
      if (distance <= length && length > Scalar(0)) {
        return path_[k - 1] + segment * (distance / length);
      }
      distance -= length;
    }
    return path_[path_.size() - 1];
  }

  typename Generator::Models models_{};
  TrajectoryGeneratorParameters<Scalar> parameters_{};
  StaticVector<ExecutionCopy<Scalar>, MaxCopies> copies_;
  StaticVector<Point, MaxVia> via_;
  StaticVector<Point, MaxVia + 2> path_;
  Point stroke_anchor_ = Point::Zero();
  ExecutionLimits<Scalar> limits_{};
  std::optional<PhaseOscillator<Scalar>> transit_brake_;  // Eq. (4)'s factor for transits
  std::optional<Generator> generator_;
  std::size_t current_ = 0;
  ExecutionState state_ = ExecutionState::done;
  Point set_point_ = Point::Zero();
  Scalar path_length_ = Scalar(0);
  Scalar travelled_ = Scalar(0);
  Point stroke_velocity_ = Point::Zero();
  std::uint32_t stroke_steps_ = 0;
};

}  // namespace wiper
