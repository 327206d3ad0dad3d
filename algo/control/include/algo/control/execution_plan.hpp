#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "algo/core/point2.hpp"
#include "algo/core/result.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/primitives/phase_oscillator.hpp"
#include "algo/primitives/planar_transform.hpp"
#include "algo/primitives/trajectory_generator.hpp"

namespace wiper {

/// One copy of the plan in execution order: H of Eq. (7) as the world point where the
/// stroke's anchor (its phase-0 point) goes, rotation and scale, the waypoints of the
/// transition into it (`via[first_via … first_via + via_count)`, around keep-outs), and where
/// the stroke is entered: one whole period from `entry_phase`, forward or reversed (the
/// transition ends at the stroke's point there, and the next one leaves from it).
template <typename Scalar>
struct ExecutionCopy {
  Point2<Scalar> anchor = Point2<Scalar>::Zero();
  Scalar rotation_rad = Scalar(0);
  Scalar scale = Scalar(1);
  std::uint16_t first_via = 0;
  std::uint16_t via_count = 0;
  Scalar entry_phase = Scalar(0);  ///< in [0, 1)
  bool reversed = false;

  StrokeEntry<Scalar> entry() const { return {entry_phase, reversed}; }
};

/// Where the tool goes after the last copy (`wipe plan --end`): a transition through
/// `via[first_via … first_via + via_count)` to `point`. Without one the set-point rests where
/// the last stroke ended.
template <typename Scalar>
struct ExecutionEnd {
  bool enabled = false;
  Point2<Scalar> point = Point2<Scalar>::Zero();
  std::uint16_t first_via = 0;
  std::uint16_t via_count = 0;
};

/// Speed of the executor's own set-point on transits (m/s). The strokes' speed limit is the
/// filter's max_speed (§III-C).
template <typename Scalar>
struct ExecutionLimits {
  Scalar transit_speed_m_s = Scalar(0.15);
};

/// A plan made ready for the 1 ms tick (PlanExecutor::start): validated once, with H of
/// Eq. (7) of every copy and the length of every transition's waypoint path computed ahead, so
/// that starting a plan and switching copies cost the tick the same for one copy or for
/// MaxCopies. Prepared in the background; it must not change while it executes (the executor
/// reads it in place). Allocation-free; large: make it static.
template <typename Scalar, std::size_t MaxKernels, std::size_t MaxCopies, std::size_t MaxVia>
class ExecutionPlan {
 public:
  using Generator = TrajectoryGenerator<Scalar, 2, MaxKernels>;
  using Point = Point2<Scalar>;

  /// The stroke's models and generator parameters, the copies in execution order with their
  /// waypoints, the stroke's phase-0 point, and optionally where the tool goes at the end.
  /// empty_input for no copies; over_capacity; out_of_range for a via range outside `via`, a
  /// scale <= 0, an entry phase outside [0, 1) or a transit speed <= 0; non_finite_input for
  /// NaN/Inf; the generator's errors pass through. Nothing changes on an error.
  /// O(copies + via): run it outside the tick.
  Status prepare(const typename Generator::Models& models,
                 const TrajectoryGeneratorParameters<Scalar>& parameters,
                 std::span<const ExecutionCopy<Scalar>> copies, std::span<const Point> via,
                 const Point& stroke_anchor, const ExecutionLimits<Scalar>& limits = {},
                 const ExecutionEnd<Scalar>& end = {}) {
    if (copies.empty()) {
      return Status::empty_input;
    }
    if (copies.size() > MaxCopies || via.size() > MaxVia) {
      return Status::over_capacity;
    }
    if (!stroke_anchor.allFinite() || !is_finite(limits.transit_speed_m_s)) {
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
      WIPER_TRY(transform_of(c, stroke_anchor).status());
      WIPER_TRY(c.entry().validate());
      if (static_cast<std::size_t>(c.first_via) + c.via_count > via.size()) {
        return Status::out_of_range;
      }
    }
    if (end.enabled && !end.point.allFinite()) {
      return Status::non_finite_input;
    }
    if (end.enabled && static_cast<std::size_t>(end.first_via) + end.via_count > via.size()) {
      return Status::out_of_range;
    }
    // The generator (its filter discretised here, once) and the transits' braking, which the
    // tick restarts at each stroke.
    Result<Generator> generator =
        Generator::create(models, parameters, PlanarTransform<Scalar>(), stroke_anchor);
    WIPER_TRY(generator.status());
    Result<PhaseOscillator<Scalar>> brake = PhaseOscillator<Scalar>::create(parameters.oscillator);
    WIPER_TRY(brake.status());
    generator_.emplace(generator.value());
    parameters_ = parameters;
    WIPER_TRY(copies_.assign(copies));
    WIPER_TRY(via_.assign(via));
    transforms_.clear();
    entry_points_.clear();
    via_lengths_.clear();
    for (const ExecutionCopy<Scalar>& c : copies) {
      (void)transforms_.push_back(transform_of(c, stroke_anchor).value());
      (void)entry_points_.push_back(entry_point_of(models, transforms_.back(), c));
      (void)via_lengths_.push_back(
          path_length(via, c.first_via, c.via_count, entry_points_.back()));
    }
    end_ = end;
    end_via_length_ =
        end.enabled ? path_length(via, end.first_via, end.via_count, end.point) : Scalar(0);
    stroke_anchor_ = stroke_anchor;
    limits_ = limits;
    transit_brake_ = brake.value();
    return Status::ok;
  }

  /// H of Eq. (7) for a copy: the stroke's anchor goes to the copy's anchor. Computed in double
  /// (the same H on host and target, and no float rounding of large translations).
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

  /// Where `copy`'s stroke begins and ends: the model at its entry phase, placed by H.
  static Result<Point> entry_point_of(const typename Generator::Models& models,
                                      const ExecutionCopy<Scalar>& copy,
                                      const Point& stroke_anchor) {
    const Result<PlanarTransform<Scalar>> h = transform_of(copy, stroke_anchor);
    WIPER_TRY(h.status());
    return entry_point_of(models, *h, copy);
  }

  /// No copies: not prepared (or prepared and cleared).
  bool empty() const { return copies_.empty(); }
  void clear() { copies_.clear(); }
  std::size_t size() const { return copies_.size(); }
  const ExecutionCopy<Scalar>& copy(std::size_t i) const { return copies_[i]; }
  const PlanarTransform<Scalar>& transform(std::size_t i) const { return transforms_[i]; }
  /// Where copy i's stroke begins and ends (the model at its entry phase, placed by H): its
  /// transition's goal. The anchor itself for entry phase 0.
  const Point& entry_point(std::size_t i) const { return entry_points_[i]; }
  /// The length of copy i's transition from its first waypoint to its entry point (0 without
  /// any).
  Scalar via_length(std::size_t i) const { return via_lengths_[i]; }
  const ExecutionEnd<Scalar>& end() const { return end_; }
  /// The end transition's length from its first waypoint to the end point.
  Scalar end_via_length() const { return end_via_length_; }
  const Point& via(std::size_t k) const { return via_[k]; }
  /// Waypoints via[first … first + count): a copy's or the end's (ranges prepare() checked).
  std::span<const Point> via(std::size_t first, std::size_t count) const {
    return via_.span().subspan(first, count);
  }
  /// The stroke's generator, ready to restart (TrajectoryGenerator::restart) at each stroke.
  const Generator& generator() const { return *generator_; }
  const TrajectoryGeneratorParameters<Scalar>& parameters() const { return parameters_; }
  const ExecutionLimits<Scalar>& limits() const { return limits_; }
  const PhaseOscillator<Scalar>& transit_brake() const { return *transit_brake_; }
  const Point& stroke_anchor() const { return stroke_anchor_; }

 private:
  static Point entry_point_of(const typename Generator::Models& models,
                              const PlanarTransform<Scalar>& h, const ExecutionCopy<Scalar>& copy) {
    const Scalar psi = copy.entry_phase;
    return h.apply(Point(models[0].evaluate(psi), models[1].evaluate(psi)));
  }

  // From the first of `count` waypoints through the rest to `to`; the leg from where the
  // transit starts is added when it starts.
  static Scalar path_length(std::span<const Point> via, std::size_t first, std::size_t count,
                            const Point& to) {
    Scalar length = Scalar(0);
    for (std::size_t k = 0; k < count; ++k) {
      const Point& next = k + 1 < count ? via[first + k + 1] : to;
      length += (next - via[first + k]).norm();
    }
    return length;
  }

  std::optional<Generator> generator_;
  TrajectoryGeneratorParameters<Scalar> parameters_{};
  StaticVector<ExecutionCopy<Scalar>, MaxCopies> copies_;
  StaticVector<PlanarTransform<Scalar>, MaxCopies> transforms_;
  StaticVector<Point, MaxCopies> entry_points_;
  StaticVector<Scalar, MaxCopies> via_lengths_;
  ExecutionEnd<Scalar> end_{};
  Scalar end_via_length_ = Scalar(0);
  StaticVector<Point, MaxVia> via_;
  Point stroke_anchor_ = Point::Zero();
  ExecutionLimits<Scalar> limits_{};
  std::optional<PhaseOscillator<Scalar>> transit_brake_;  // Eq. (4)'s factor for transits
};

}  // namespace wiper
