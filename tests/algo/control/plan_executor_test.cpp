#include "algo/control/plan_executor.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "executor_fixture.hpp"
#include "unit_test.hpp"

namespace {

using wiper::ExecutionState;
using wiper::Status;
using wiper::test::executor::Copy;
using wiper::test::executor::Executor;
using wiper::test::executor::models;
using wiper::test::executor::parameters;
using wiper::test::executor::Plan;
using wiper::test::executor::Point;
using wiper::test::executor::stroke_anchor;

// Prepares `copies` and `via` into a static plan (large: off the target stack) and starts it.
Status start(Executor& executor, std::span<const Copy> copies, std::span<const Point> via,
             const Point& measured) {
  static Plan plan;
  WIPER_TRY(plan.prepare(models(), parameters(), copies, via, stroke_anchor()));
  return executor.start(plan, measured);
}

double distance_to_segment(const Point& p, const Point& a, const Point& b) {
  const Point ab = b - a;
  const double t = std::fmax(0.0, std::fmin(1.0, (p - a).dot(ab) / ab.squaredNorm()));
  return (a + t * ab - p).norm();
}

}  // namespace

TEST_GROUP(PlanExecutor){};

TEST(PlanExecutor, OnePeriodPerCopyInOrderWithHSwitchedAtTheWrap) {
  // Three copies without waypoints: the filter carries the set-point over (§III-C).
  const std::array<Copy, 3> copies{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0},
                                    {Point(0.6, 0.2), 0.5, 1.1, 0, 0},
                                    {Point(0.6, 0.5), -1.0, 0.9, 0, 0}}};
  static Executor executor;  // large: keep it off the 32 KiB target stack
  const Point start = copies[0].anchor;
  CHECK_EQUAL(Status::ok, ::start(executor, copies, {}, start));
  Point measured = start;
  Point measured_velocity = Point::Zero();
  int wraps = 0;
  int steps = 0;
  std::array<int, 3> steps_on{};
  std::uint16_t last_placement = 0;
  while (executor.state() != ExecutionState::done && steps < 20000) {
    const auto s = executor.step(measured, measured_velocity);
    CHECK_EQUAL(Status::ok, s.status());
    CHECK(s->placement >= last_placement);  // in order, never back
    last_placement = s->placement;
    ++steps_on[s->placement];
    wraps += s->wrapped ? 1 : 0;
    measured = s->desired;  // perfect tracking
    measured_velocity = s->velocity;
    ++steps;
  }
  CHECK_EQUAL(3, wraps);
  // One period each; the second and third longer by the braked crossing (0.3 m at the filter's
  // 0.5 m/s: ~0.6 s).
  CHECK(steps_on[0] >= 3990 && steps_on[0] <= 4040);
  CHECK(steps_on[1] >= 4400 && steps_on[1] <= 4800);
  CHECK(steps_on[2] >= 4400 && steps_on[2] <= 4800);
  // Each copy's stroke is the model under its H: at the end the set-point is near the last
  // copy's anchor (the stroke's phase-0 point), within the filter's lag.
  CHECK((executor.set_point() - copies[2].anchor).norm() < 0.02);
}

TEST(PlanExecutor, StartedFromALaterCopyItRunsAsThePlanOfTheCopiesLeft) {
  // A resume: the arm stopped somewhere off the plan; copies 1 and 2 are left. The reference
  // is the plan made of those two copies alone, started from the same point.
  const std::array<Copy, 3> copies{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0},
                                    {Point(0.6, 0.2), 0.5, 1.1, 0, 0},
                                    {Point(0.6, 0.5), -1.0, 0.9, 0, 0}}};
  static Executor resumed;
  static Executor reference;
  static Plan plan;
  static Plan left;
  CHECK_EQUAL(Status::ok, plan.prepare(models(), parameters(), copies, {}, stroke_anchor()));
  CHECK_EQUAL(Status::ok, left.prepare(models(), parameters(), std::span(copies).subspan(1), {},
                                       stroke_anchor()));
  const Point stopped_at(0.45, 0.1);
  CHECK_EQUAL(Status::out_of_range, resumed.start(plan, stopped_at, 3));  // past the last copy
  CHECK_EQUAL(Status::invalid_state, resumed.step(stopped_at).status());  // nothing started
  CHECK_EQUAL(Status::ok, resumed.start(plan, stopped_at, 1));
  CHECK_EQUAL(Status::ok, reference.start(left, stopped_at));
  Point measured = stopped_at;
  std::array<int, 3> wraps{};
  int steps = 0;
  for (; steps < 20000 && resumed.state() != ExecutionState::done; ++steps) {
    const auto s = resumed.step(measured);
    const auto r = reference.step(measured);
    CHECK_EQUAL(Status::ok, s.status());
    CHECK(s->state == r->state);
    CHECK_EQUAL(r->placement + 1, s->placement);
    CHECK((s->desired - r->desired).norm() < 1e-12);
    DOUBLES_EQUAL(r->phase, s->phase, 1e-12);
    wraps[s->placement] += s->wrapped ? 1 : 0;
    measured = s->desired;
  }
  CHECK(reference.state() == ExecutionState::done);
  CHECK(steps > 8000);       // two periods at least
  CHECK_EQUAL(0, wraps[0]);  // copy 0 was done before the stop
  CHECK_EQUAL(1, wraps[1]);
  CHECK_EQUAL(1, wraps[2]);
}

TEST(PlanExecutor, ATransitFollowsItsWaypointsAtTheTransitSpeed) {
  const std::array<Point, 2> via{{Point(0.3, 0.6), Point(0.8, 0.6)}};
  const std::array<Copy, 2> copies{
      {{Point(0.3, 0.2), 0.0, 1.0, 0, 0}, {Point(0.8, 0.2), 0.0, 1.0, 0, 2}}};
  static Executor executor;
  CHECK_EQUAL(Status::ok, start(executor, copies, via, copies[0].anchor));
  Point measured = copies[0].anchor;
  std::array<double, 2> closest{1.0, 1.0};
  double fastest = 0.0;
  int transit_steps = 0;
  for (int k = 0; k < 40000 && executor.state() != ExecutionState::done; ++k) {
    const auto s = executor.step(measured);
    CHECK_EQUAL(Status::ok, s.status());
    if (s->state == ExecutionState::transit && s->placement == 1) {
      ++transit_steps;
      // On the polyline end of stroke → via[0] → via[1] → copy 1's anchor.
      const double off = std::fmin(distance_to_segment(s->desired, via[0], via[1]),
                                   distance_to_segment(s->desired, via[1], copies[1].anchor));
      CHECK(off < 1e-9 || distance_to_segment(s->desired, measured, via[0]) < 1e-3);
      fastest = std::fmax(fastest, s->velocity.norm());
      for (std::size_t i = 0; i < 2; ++i) {
        closest[i] = std::fmin(closest[i], (s->desired - via[i]).norm());
      }
    }
    measured = s->desired;
  }
  CHECK(executor.state() == ExecutionState::done);
  CHECK(closest[0] < 1e-3 && closest[1] < 1e-3);  // through every waypoint
  CHECK(fastest <= 0.15 + 1e-9);
  // ~0.4 + 0.5 + 0.4 m at 0.15 m/s.
  CHECK(transit_steps > 8000 && transit_steps < 9500);
}

TEST(PlanExecutor, AHeldArmHaltsThePhaseAndTheTransit) {
  const std::array<Point, 1> via{{Point(0.3, 0.6)}};
  const std::array<Copy, 2> copies{
      {{Point(0.3, 0.2), 0.0, 1.0, 0, 0}, {Point(0.8, 0.2), 0.0, 1.0, 0, 1}}};
  static Executor executor;
  CHECK_EQUAL(Status::ok, start(executor, copies, via, copies[0].anchor));
  Point measured = copies[0].anchor;
  for (int k = 0; k < 300; ++k) {
    measured = executor.step(measured)->desired;
  }
  const double phase = executor.step(measured)->phase;
  const Point held = measured + Point(0.05, 0.0);  // pushed 5 cm away and held there for 1 s
  double last = phase;
  for (int k = 0; k < 1000; ++k) {
    last = executor.step(held)->phase;
  }
  CHECK(last - phase < 0.01);  // ≤ 1 % of a period
  CHECK(last - phase > 0.0);
}

TEST(PlanExecutor, BadPlansAreRefusedAndNothingChanges) {
  static Executor executor;
  static Plan plan;
  const std::array<Copy, 1> one{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0}}};
  const std::array<Copy, 2> two{
      {{Point(0.3, 0.2), 0.0, 1.0, 0, 0}, {Point(0.5, 0.2), 0.0, 1.0, 0, 1}}};
  const std::array<Copy, 1> bad_via{{{Point(0.3, 0.2), 0.0, 1.0, 0, 3}}};
  const std::array<Copy, 1> bad_scale{{{Point(0.3, 0.2), 0.0, 0.0, 0, 0}}};
  const std::array<Copy, 1> nan_anchor{{{Point(NAN, 0.2), 0.0, 1.0, 0, 0}}};
  const std::array<Point, 1> via{{Point(0.1, 0.1)}};
  const Point start(0.3, 0.2);
  CHECK_EQUAL(Status::invalid_state, executor.step(start).status());
  CHECK_EQUAL(Status::empty_input, executor.start(plan, start));  // not prepared
  CHECK_EQUAL(Status::ok, plan.prepare(models(), parameters(), two, via, stroke_anchor()));
  CHECK_EQUAL(Status::empty_input, plan.prepare(models(), parameters(), {}, {}, stroke_anchor()));
  CHECK_EQUAL(Status::out_of_range,
              plan.prepare(models(), parameters(), bad_via, via, stroke_anchor()));
  CHECK_EQUAL(Status::out_of_range,
              plan.prepare(models(), parameters(), bad_scale, {}, stroke_anchor()));
  CHECK_EQUAL(Status::non_finite_input,
              plan.prepare(models(), parameters(), nan_anchor, {}, stroke_anchor()));
  std::array<Copy, 9> too_many{};
  CHECK_EQUAL(Status::over_capacity,
              plan.prepare(models(), parameters(), too_many, {}, stroke_anchor()));
  wiper::ExecutionLimits<double> stopped;
  stopped.transit_speed_m_s = 0.0;
  CHECK_EQUAL(Status::out_of_range,
              plan.prepare(models(), parameters(), one, {}, stroke_anchor(), stopped));
  // The plan prepared first is intact: its copies, waypoints and the transition's length.
  CHECK_EQUAL(2u, plan.size());
  CHECK_EQUAL(1u, plan.copy(1).via_count);
  DOUBLES_EQUAL((two[1].anchor - via[0]).norm(), plan.via_length(1), 1e-12);
  DOUBLES_EQUAL(0.0, plan.via_length(0), 0.0);
  CHECK_EQUAL(Status::invalid_state, executor.step(start).status());
  CHECK_EQUAL(Status::non_finite_input, executor.start(plan, Point(NAN, 0.0)));
  CHECK_EQUAL(Status::invalid_state, executor.step(start).status());
  CHECK_EQUAL(Status::ok, executor.start(plan, start));
  CHECK_EQUAL(Status::non_finite_input, executor.step(Point(0.0, INFINITY)).status());
}

TEST(PlanExecutor, ThePreparedHIsEquation7ForEachCopy) {
  // H maps the stroke's anchor onto the copy's anchor, rotated and scaled about it.
  static Plan plan;
  const std::array<Copy, 2> copies{
      {{Point(0.3, 0.2), 0.0, 1.0, 0, 0}, {Point(0.6, -0.1), 0.7, 1.3, 0, 0}}};
  CHECK_EQUAL(Status::ok, plan.prepare(models(), parameters(), copies, {}, stroke_anchor()));
  const Point a = stroke_anchor();
  const Point off(0.02, -0.01);
  for (std::size_t i = 0; i < copies.size(); ++i) {
    const Point at = plan.transform(i).apply<2>(a);
    CHECK((at - copies[i].anchor).norm() < 1e-12);
    const double c = std::cos(copies[i].rotation_rad) * copies[i].scale;
    const double s = std::sin(copies[i].rotation_rad) * copies[i].scale;
    const Point expected =
        copies[i].anchor + Point(c * off.x() - s * off.y(), s * off.x() + c * off.y());
    CHECK((plan.transform(i).apply<2>(Point(a + off)) - expected).norm() < 1e-12);
  }
}

TEST(PlanExecutor, EachCopyRunsOneWholePeriodFromItsEntryPhaseEitherWayThenTheToolGoesToTheEnd) {
  // Copy 0 forward from φ = 0.25, copy 1 reversed from φ = 0.6 (no waypoints: the filter
  // carries over), then a transit through one waypoint to the end point.
  std::array<Copy, 2> copies{
      {{Point(0.3, 0.2), 0.0, 1.0, 0, 0}, {Point(0.6, 0.25), 0.4, 1.1, 0, 0}}};
  copies[0].entry_phase = 0.25;
  copies[1].entry_phase = 0.6;
  copies[1].reversed = true;
  const std::array<Point, 1> via{{Point(0.7, 0.6)}};
  wiper::ExecutionEnd<double> end;
  end.enabled = true;
  end.point = Point(0.2, 0.6);
  end.first_via = 0;
  end.via_count = 1;
  static Plan plan;
  CHECK_EQUAL(Status::ok,
              plan.prepare(models(), parameters(), copies, via, stroke_anchor(), {}, end));
  // The entry point is the model at the entry phase under the copy's H (Eq. (7)).
  const auto m = models();
  auto model_at = [&](std::size_t i, double psi) {
    return Point(plan.transform(i).apply<2>(Point(m[0].evaluate(psi), m[1].evaluate(psi))));
  };
  for (std::size_t i = 0; i < copies.size(); ++i) {
    CHECK((plan.entry_point(i) - model_at(i, copies[i].entry_phase)).norm() < 1e-12);
  }
  static Executor executor;
  const Point start = plan.entry_point(0);
  CHECK_EQUAL(Status::ok, executor.start(plan, start));
  Point measured = start;
  Point measured_velocity = Point::Zero();
  int wraps = 0;
  double worst_goal_error = 0.0;
  bool reached_end = false;
  for (int k = 0; k < 30000 && executor.state() != ExecutionState::done; ++k) {
    const auto s = executor.step(measured, measured_velocity);
    CHECK_EQUAL(Status::ok, s.status());
    wraps += s->wrapped ? 1 : 0;
    if (s->state == ExecutionState::stroke && !s->wrapped && wraps < 2) {
      // ψ = entry ± φ: the set-point trails the model there by the filter's lag only.
      const Copy& c = copies[s->placement];
      const double psi =
          std::fmod((c.reversed ? c.entry_phase - s->phase : c.entry_phase + s->phase) + 1.0, 1.0);
      if (s->phase > 0.05 && s->phase < 0.95) {
        worst_goal_error =
            std::fmax(worst_goal_error, (s->desired - model_at(s->placement, psi)).norm());
      }
    }
    if (s->state == ExecutionState::transit && wraps == 2) {
      CHECK_EQUAL(1, s->placement);  // the end's transit belongs to the last copy
      reached_end = (s->desired - end.point).norm() < 1e-9 || reached_end;
    }
    measured = s->desired;
    measured_velocity = s->velocity;
  }
  CHECK(executor.state() == ExecutionState::done);
  CHECK_EQUAL(2, wraps);
  CHECK(reached_end);
  CHECK((executor.set_point() - end.point).norm() < 1e-12);
  CHECK(worst_goal_error < 0.02);
  // A reversed copy's stroke really runs backwards: the goal a quarter period after its entry
  // is the model at entry − 0.25, not + 0.25 (distinct points on this stroke).
  CHECK((model_at(1, 0.35) - model_at(1, 0.85)).norm() > 0.01);
}

TEST(PlanExecutor, AnEntryPhaseOutsideAPeriodOrABadEndIsRefused) {
  static Plan plan;
  // A plan prepared first (entered at 0.25, reversed): every refusal below leaves it as it is.
  std::array<Copy, 2> kept{{{Point(0.6, 0.2), 0.4, 1.0, 0, 0}, {Point(0.9, 0.2), 0.0, 1.0, 0, 0}}};
  kept[0].entry_phase = 0.25;
  kept[0].reversed = true;
  CHECK_EQUAL(Status::ok, plan.prepare(models(), parameters(), kept, {}, stroke_anchor()));
  const Point kept_entry = plan.entry_point(0);
  std::array<Copy, 1> copy{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0}}};
  copy[0].entry_phase = 1.0;
  CHECK_EQUAL(Status::out_of_range,
              plan.prepare(models(), parameters(), copy, {}, stroke_anchor()));
  copy[0].entry_phase = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(Status::non_finite_input,
              plan.prepare(models(), parameters(), copy, {}, stroke_anchor()));
  copy[0].entry_phase = 0.5;
  wiper::ExecutionEnd<double> end;
  end.enabled = true;
  end.point = Point(INFINITY, 0.0);
  CHECK_EQUAL(Status::non_finite_input,
              plan.prepare(models(), parameters(), copy, {}, stroke_anchor(), {}, end));
  end.point = Point(0.1, 0.1);
  end.via_count = 1;
  CHECK_EQUAL(Status::out_of_range,
              plan.prepare(models(), parameters(), copy, {}, stroke_anchor(), {}, end));
  CHECK_EQUAL(2u, plan.size());
  CHECK(plan.copy(0).reversed);
  DOUBLES_EQUAL(0.25, plan.copy(0).entry_phase, 0.0);
  CHECK((plan.entry_point(0) - kept_entry).norm() == 0.0);
  CHECK(!plan.end().enabled);
}

namespace {

// The stroke's peak |df/dφ| and |d²f/dφ²|, sampled twice as finely as the executor does, by
// central differences (converged here: 500, 1 000 and 2 000 phases agree to 0.1 %; beyond
// 10 000 the kernel sum's rounding, times N², takes over).
void stroke_peaks(double& speed, double& acceleration) {
  const auto m = models();
  constexpr int kSamples = 2000;
  const auto at = [&m](int i) {
    const double phase = static_cast<double>((i + kSamples) % kSamples) / kSamples;
    return Point(m[0].evaluate(phase), m[1].evaluate(phase));
  };
  speed = 0.0;
  acceleration = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    speed = std::fmax(speed, (at(i + 1) - at(i - 1)).norm() * kSamples / 2.0);
    acceleration =
        std::fmax(acceleration, (at(i + 1) - at(i) * 2.0 + at(i - 1)).norm() * kSamples * kSamples);
  }
}

}  // namespace

TEST(PlanExecutor, ThePeriodKeepsTheStrokeWithinTheFiltersSpeedAndAccelerationLimits) {
  double speed = 0.0;
  double acceleration = 0.0;
  stroke_peaks(speed, acceleration);
  wiper::SecondOrderFilterParameters filter;
  const double scale = 1.3;
  // Slow enough for both: the taught period stands.
  DOUBLES_EQUAL(30.0, Executor::period_within_limits(models(), 30.0, scale, filter), 1e-12);
  // Taught fast, the speed limit binds: v·s/T = 0.8·v_max.
  filter.max_acceleration = 1e9;
  DOUBLES_EQUAL(speed * scale / (0.8 * filter.max_speed),
                Executor::period_within_limits(models(), 0.1, scale, filter),
                0.01 * speed * scale / (0.8 * filter.max_speed));
  // With the speed limit lifted the acceleration binds, to the full limit: a·s/T² = a_max.
  filter.max_speed = 1e9;
  filter.max_acceleration = 2.0;
  const double expected = std::sqrt(acceleration * scale / filter.max_acceleration);
  DOUBLES_EQUAL(expected, Executor::period_within_limits(models(), 0.1, scale, filter),
                0.01 * expected);
}
