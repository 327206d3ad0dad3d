#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "algo/control/execution_plan.hpp"
#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/primitives/trajectory_generator.hpp"

namespace wiper {

enum class ExecutionState : std::uint8_t {
  transit,  ///< following a transition's waypoints to the next copy's start (or the plan's end)
  stroke,   ///< the generator runs the stroke under this copy's H
  done,     ///< every copy wiped: the set-point rests at the plan's end or where the last
            ///< stroke ended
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

/// Runs a plan (§III-C): the generator wipes one period per copy from the copy's entry phase,
/// forward or reversed; at each phase wrap H (and the entry) switches to the next copy and the
/// filter (Eqs. (8)-(9)) carries the set-point over while the braking (Eq. (4)) holds the phase
/// until the arm has arrived. A transition with waypoints (routed around a keep-out) is
/// followed instead by the executor's own set-point at the transit speed, braked by the same
/// law, and the next copy's stroke starts at rest at its end; so is the transit to the plan's
/// end point, if it has one.
/// The plan is prepared ahead (ExecutionPlan) and read in place, so a step, a start and a copy
/// switch each cost a bounded amount however long the plan. Allocation-free.
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
class PlanExecutor {
 public:
  using Generator = TrajectoryGenerator<Scalar, 2, MaxKernels>;
  using Point = Point2<Scalar>;
  using Step = ExecutionStep<Scalar>;

  using Plan = ExecutionPlan<Scalar, MaxKernels, MaxCopies, MaxVia>;

  /// Starts `plan` at the measured position: first the transit into copy `first_copy` (through
  /// its waypoints), then that copy and the ones after it — 0 for the whole plan, the first copy
  /// not completed to resume one that stopped. The plan is read in place until the executor is
  /// started again: it must not change meanwhile. empty_input for a plan not prepared;
  /// out_of_range for a first copy past its last; non_finite_input for NaN/Inf. Nothing changes
  /// on an error.
  Status start(const Plan& plan, const Point& measured, std::size_t first_copy = 0) {
    if (plan.empty()) {
      return Status::empty_input;
    }
    if (first_copy >= plan.size()) {
      return Status::out_of_range;
    }
    if (!measured.allFinite()) {
      return Status::non_finite_input;
    }
    plan_ = &plan;
    generator_ = plan.generator();  // prepared: the one copy of its models, here and not later
    current_ = first_copy;
    set_point_ = measured;
    begin_transit(first_copy, measured, transit_into(first_copy), false);
    return Status::ok;
  }

  /// One control period from the measured tool position (and velocity, see
  /// TrajectoryGenerator::step) in the plane. non_finite_input (and nothing changes) for
  /// NaN/Inf; invalid_state before start().
  Result<Step> step(const Point& measured, const Point& measured_velocity = Point::Zero()) {
    if (!measured.allFinite() || !measured_velocity.allFinite()) {
      return Status::non_finite_input;
    }
    if (plan_ == nullptr) {
      return Status::invalid_state;
    }
    Step out{set_point_, Point::Zero(), Point::Zero(),
             Scalar(0),  Scalar(1),     static_cast<std::uint16_t>(current_),
             state_,     false};
    if (state_ == ExecutionState::transit) {
      out.braking = plan_->transit_brake().braking_factor((set_point_ - measured).norm());
      travelled_ += plan_->limits().transit_speed_m_s * dt() * out.braking;
      const Point previous = set_point_;
      set_point_ = advance_along_path(travelled_);
      out.desired = set_point_;
      out.velocity = (set_point_ - previous) / dt();
      if (!(travelled_ < path_length_)) {
        arrive();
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
      out.acceleration = (g->velocity - stroke_velocity_) / dt();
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
  std::size_t copies() const { return plan_ != nullptr ? plan_->size() : 0; }
  const Point& set_point() const { return set_point_; }

  /// The period at which a stroke taught with `period_s`, placed at up to `scale_max`, keeps
  /// its set-point speed within `fraction` of the filter's limit (§III-C) and its acceleration
  /// within the filter's (a limit for the crossings between copies, which a stroke may use to
  /// the full): the taught period if it is slow enough, else longer (the speed scales with
  /// 1/T, the acceleration with 1/T²). The limits would otherwise cut the stroke's corners and
  /// the plan's footprints would not be what is wiped. Samples f(φ) at 1 000 phases.
  static Scalar period_within_limits(const typename Generator::Models& models, Scalar period_s,
                                     Scalar scale_max, const SecondOrderFilterParameters& filter,
                                     Scalar fraction = Scalar(0.8)) {
    constexpr int kSamples = 1000;
    const auto at = [&models](int i) {
      const Scalar phase = static_cast<Scalar>((i + kSamples) % kSamples) / Scalar(kSamples);
      return Point(models[0].evaluate(phase), models[1].evaluate(phase));
    };
    Scalar speed_peak = Scalar(0);         // |df/dφ|
    Scalar acceleration_peak = Scalar(0);  // |d²f/dφ²|
    Point previous = at(-1);
    Point here = at(0);
    for (int i = 1; i <= kSamples; ++i) {
      const Point next = at(i);
      const Scalar speed = (next - here).norm() * Scalar(kSamples);
      const Scalar acceleration =
          (next - here * Scalar(2) + previous).norm() * Scalar(kSamples) * Scalar(kSamples);
      speed_peak = speed > speed_peak ? speed : speed_peak;
      acceleration_peak = acceleration > acceleration_peak ? acceleration : acceleration_peak;
      previous = here;
      here = next;
    }
    const Scalar speed = speed_peak * scale_max / period_s;
    const Scalar speed_allowed = fraction * static_cast<Scalar>(filter.max_speed);
    const Scalar for_speed = speed > speed_allowed ? period_s * speed / speed_allowed : period_s;
    const Scalar acceleration = acceleration_peak * scale_max / (period_s * period_s);
    const auto acceleration_allowed = static_cast<Scalar>(filter.max_acceleration);
    const Scalar for_acceleration = acceleration > acceleration_allowed
                                        ? period_s * sqrt(acceleration / acceleration_allowed)
                                        : period_s;
    return for_speed > for_acceleration ? for_speed : for_acceleration;
  }

 private:
  // The period of copy `current_` ended at `end`: the next copy follows by the filter (H was
  // queued and has switched now) or by a transit along its waypoints; after the last, the
  // transit to the plan's end point, if any.
  void finish_period(const Point& end) {
    if (current_ + 1 >= plan_->size()) {
      set_point_ = end;
      if (plan_->end().enabled) {
        const ExecutionEnd<Scalar>& e = plan_->end();
        begin_transit(current_, end, {e.first_via, e.via_count, e.point, plan_->end_via_length()},
                      true);
      } else {
        state_ = ExecutionState::done;
      }
      return;
    }
    ++current_;
    if (plan_->copy(current_).via_count > 0) {
      begin_transit(current_, end, transit_into(current_), false);
    } else {
      queue_next();
    }
  }

  // A transit's path after where it starts: waypoints via[first … first + count), then `to`.
  struct TransitPath {
    std::uint16_t first_via;
    std::uint16_t via_count;
    Point to;
    Scalar via_length;  // from the first waypoint to `to`
  };
  TransitPath transit_into(std::size_t copy) const {
    const ExecutionCopy<Scalar>& c = plan_->copy(copy);
    return {c.first_via, c.via_count, plan_->entry_point(copy), plan_->via_length(copy)};
  }

  std::size_t path_points() const { return transit_.via_count + std::size_t{2}; }
  Point path_point(std::size_t k) const {
    if (k == 0) {
      return transit_from_;
    }
    return k <= transit_.via_count ? plan_->via(transit_.first_via + k - 1) : transit_.to;
  }

  void begin_transit(std::size_t copy, const Point& from, const TransitPath& path, bool to_end) {
    state_ = ExecutionState::transit;
    current_ = copy;
    transit_ = path;
    transit_to_end_ = to_end;
    transit_from_ = from;
    path_length_ = (path_point(1) - from).norm() + path.via_length;
    travelled_ = Scalar(0);
    segment_ = 1;
    segment_begin_ = Scalar(0);
    if (!(path_length_ > Scalar(0))) {
      arrive();
    }
  }

  void arrive() {
    if (transit_to_end_) {
      state_ = ExecutionState::done;
      set_point_ = transit_.to;
      return;
    }
    begin_stroke(current_);
  }

  void begin_stroke(std::size_t copy) {
    // Restarted in place: a stroke start neither copies the models nor discretises them.
    (void)generator_->restart(plan_->transform(copy), set_point_, Scalar(0),
                              plan_->copy(copy).entry());  // validated by prepare()
    state_ = ExecutionState::stroke;
    stroke_steps_ = 0;
    stroke_velocity_ = Point::Zero();
    current_ = copy;
    queue_next();
  }

  void queue_next() {
    const std::size_t next = current_ + 1;
    if (next < plan_->size() && plan_->copy(next).via_count == 0) {
      generator_->set_next_transform(plan_->transform(next), plan_->copy(next).entry());
    }
  }

  // The point `distance` along the transit's path. The distance only grows, so the segment
  // it lies on is found from the last one: one segment a tick at transit speeds.
  Point advance_along_path(Scalar distance) {
    for (; segment_ < path_points(); ++segment_) {
      const Point from = path_point(segment_ - 1);
      const Point segment = path_point(segment_) - from;
      const Scalar length = segment.norm();
      if (distance - segment_begin_ <= length && length > Scalar(0)) {
        return from + segment * ((distance - segment_begin_) / length);
      }
      if (segment_ + 1 == path_points()) {
        break;
      }
      segment_begin_ += length;
    }
    return path_point(path_points() - 1);
  }

  Scalar dt() const { return static_cast<Scalar>(plan_->parameters().filter.dt); }

  const Plan* plan_ = nullptr;
  std::optional<Generator> generator_;
  std::size_t current_ = 0;
  ExecutionState state_ = ExecutionState::done;
  Point set_point_ = Point::Zero();
  Point transit_from_ = Point::Zero();
  TransitPath transit_{0, 0, Point::Zero(), Scalar(0)};
  bool transit_to_end_ = false;       // the transit after the last copy
  std::size_t segment_ = 1;           // the transit's path segment [segment_ - 1, segment_]
  Scalar segment_begin_ = Scalar(0);  // the distance along the path where it begins
  Scalar path_length_ = Scalar(0);
  Scalar travelled_ = Scalar(0);
  Point stroke_velocity_ = Point::Zero();
  std::uint32_t stroke_steps_ = 0;
};

}  // namespace wiper
