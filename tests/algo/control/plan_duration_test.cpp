#include "algo/control/plan_duration.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "algo/control/plan_executor.hpp"
#include "executor_fixture.hpp"
#include "unit_test.hpp"

namespace {

using wiper::test::executor::Copy;
using wiper::test::executor::Executor;
using wiper::test::executor::kPeriod;
using wiper::test::executor::models;
using wiper::test::executor::parameters;
using wiper::test::executor::Plan;
using wiper::test::executor::Point;
using wiper::test::executor::stroke_anchor;
using Estimator = wiper::PlanDurationEstimator<double>;
using wiper::ExecutionState;
using wiper::Status;

// The reference: the executor itself over `plan` from `from`, the arm following the set-point
// exactly (measured = desired, with its velocity). Seconds until it is done; -1 if it refused a
// step or was not done within 200 s. (The target harness's checks return from the function
// they fail in: the helpers here report, the tests check.)
double executed_s(const Plan& plan, const Point& from) {
  static Executor executor;  // large: off the target stack
  if (executor.start(plan, from) != Status::ok) {
    return -1.0;
  }
  Point measured = from;
  Point velocity = Point::Zero();
  long steps = 0;
  for (; executor.state() != ExecutionState::done && steps < 200000; ++steps) {
    const auto s = executor.step(measured, velocity);
    if (!s.ok()) {
      return -1.0;
    }
    measured = s->desired;
    velocity = s->velocity;
  }
  return executor.state() == ExecutionState::done ? static_cast<double>(steps) * 0.001 : -1.0;
}

// What the crossing from one copy's start to the next's, `d` metres away, adds; -1 if the
// estimator refused, or counted a transit.
double crossing_s(double d) {
  auto estimator = Estimator::create(kPeriod, parameters());
  if (!estimator.ok() || estimator->begin(Point(0.0, 0.0)) != Status::ok ||
      estimator->add_copy({}, Point(0.0, 0.0)) != Status::ok ||  // entered where it starts
      estimator->add_copy({}, Point(0.0, d)) != Status::ok ||
      estimator->duration().transits_s != 0.0) {
    return -1.0;
  }
  return estimator->duration().crossings_s;
}

}  // namespace

TEST_GROUP(PlanDuration){};

TEST(PlanDuration, PeriodsAndTransitsAddUpAsTheirLengthsSay) {
  // Analytic: two copies, each entered through waypoints (no filter crossings), and an end.
  auto estimator = Estimator::create(2.0, parameters(), {0.2});
  CHECK_EQUAL(Status::ok, estimator.status());
  CHECK_EQUAL(Status::invalid_state, estimator->add_copy({}, Point(0.0, 0.0)));
  CHECK_EQUAL(Status::ok, estimator->begin(Point(0.0, 0.0)));
  const std::array<Point, 1> up{{Point(0.0, 0.3)}};
  CHECK_EQUAL(Status::ok, estimator->add_copy(up, Point(0.4, 0.3)));  // 0.3 + 0.4 m
  const std::array<Point, 2> around{{Point(0.4, 0.5), Point(0.0, 0.5)}};
  CHECK_EQUAL(Status::ok, estimator->add_copy(around, Point(0.0, 0.2)));  // 0.2 + 0.4 + 0.3 m
  CHECK_EQUAL(Status::ok, estimator->add_end({}, Point(0.0, 0.0)));       // 0.2 m
  DOUBLES_EQUAL(4.0, estimator->duration().strokes_s, 1e-12);
  DOUBLES_EQUAL(1.8 / 0.2, estimator->duration().transits_s, 1e-9);
  DOUBLES_EQUAL(0.0, estimator->duration().crossings_s, 0.0);
  DOUBLES_EQUAL(13.0, estimator->duration().total_s(), 1e-9);
}

TEST(PlanDuration, ACrossingCostsItsTravelAtTheFiltersSpeedLimit) {
  // A long jump: the filter accelerates at 6 m/s² to 0.5 m/s, cruises and settles, the phase
  // all but held until the set-point is within the knee of Eq. (4) (1/α_φ = 1.7 cm, less the
  // filter's lag discounted): every further metre costs 1 / max_speed = 2 s, and the whole
  // about d / v. A jump under the knee costs almost nothing; longer jumps cost more.
  const double metre = crossing_s(1.0);
  DOUBLES_EQUAL(2.0, (metre - crossing_s(0.6)) / 0.4, 1e-3);
  DOUBLES_EQUAL(1.0 / 0.5, metre, 0.05);
  CHECK(crossing_s(0.005) >= 0.0 && crossing_s(0.005) < 0.001);
  double previous = 0.0;
  for (const double d : {0.02, 0.05, 0.1, 0.3, 0.6}) {
    const double cost = crossing_s(d);
    CHECK(cost > previous);
    previous = cost;
  }
}

TEST(PlanDuration, MatchesTheExecutorOnPlansWithCrossingsTransitsAndAnEnd) {
  struct Case {
    std::array<Copy, 4> copies;
    std::array<Point, 2> via;
    std::size_t via_used;
    Point from;
    bool end;
  };
  const std::array<Case, 3> cases{{
      // Filter crossings of 0.3, 0.3 and 0.42 m, the tool starting on the first copy.
      {{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0},
         {Point(0.6, 0.2), 0.5, 1.1, 0, 0},
         {Point(0.6, 0.5), -1.0, 0.9, 0, 0},
         {Point(0.3, 0.2), 0.2, 1.0, 0, 0, 0.25, true}}},
       {},
       0,
       Point::Zero(),
       false},
      // Short crossings (neighbouring copies, the planner's usual case) from off the plan.
      {{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0},
         {Point(0.36, 0.2), 0.0, 1.0, 0, 0},
         {Point(0.42, 0.22), 0.1, 1.0, 0, 0},
         {Point(0.48, 0.2), 0.0, 0.9, 0, 0, 0.5, false}}},
       {},
       0,
       Point(0.1, 0.1),
       false},
      // Waypoints into the third copy and to the end.
      {{{{Point(0.3, 0.2), 0.0, 1.0, 0, 0},
         {Point(0.4, 0.2), 0.0, 1.0, 0, 0},
         {Point(0.8, 0.2), 0.0, 1.0, 0, 1},
         {Point(0.8, 0.3), 0.0, 1.0, 0, 0}}},
       {{Point(0.6, 0.6), Point(0.2, 0.0)}},
       2,
       Point(0.3, 0.0),
       true},
  }};
  static Plan plan;
  for (const Case& c : cases) {
    const wiper::ExecutionEnd<double> end{c.end, Point(0.1, 0.0), 1, 1};
    CHECK_EQUAL(Status::ok, plan.prepare(models(), parameters(), c.copies,
                                         std::span<const Point>(c.via.data(), c.via_used),
                                         stroke_anchor(), {}, end));
    const Point from = c.from.isZero() ? plan.entry_point(0) : c.from;
    const auto estimate = wiper::estimate_plan_duration(plan, from);
    CHECK_EQUAL(Status::ok, estimate.status());
    const double executed = executed_s(plan, from);
    CHECK(executed > 0.0);
    // What it leaves out (the stroke's speed at the wrap, the braking as a stroke starts from
    // rest) is a few hundredths of a second a copy.
    DOUBLES_EQUAL(executed, estimate->total_s(), 0.01 * executed);
  }
}

TEST(PlanDuration, RefusesWhatCannotBeEstimated) {
  CHECK_EQUAL(Status::out_of_range, Estimator::create(0.0, parameters()).status());
  CHECK_EQUAL(Status::out_of_range, Estimator::create(1.0, parameters(), {0.0}).status());
  CHECK_EQUAL(Status::non_finite_input,
              Estimator::create(std::numeric_limits<double>::quiet_NaN(), parameters()).status());
  auto estimator = Estimator::create(1.0, parameters());
  const Point nan(std::numeric_limits<double>::quiet_NaN(), 0.0);
  CHECK_EQUAL(Status::non_finite_input, estimator->begin(nan));
  CHECK_EQUAL(Status::ok, estimator->begin(Point::Zero()));
  const std::array<Point, 1> bad{{nan}};
  CHECK_EQUAL(Status::non_finite_input, estimator->add_copy(bad, Point::Zero()));
  CHECK_EQUAL(Status::non_finite_input, estimator->add_copy({}, nan));
  DOUBLES_EQUAL(0.0, estimator->duration().total_s(), 0.0);  // nothing added on a refusal
  static Plan empty;
  empty.clear();
  CHECK_EQUAL(Status::empty_input, wiper::estimate_plan_duration(empty, Point(0.0, 0.0)).status());
}
