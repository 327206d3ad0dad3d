#include "algo/primitives/trajectory_generator.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kKernels = 16;
using Generator = wiper::TrajectoryGenerator<double, 2, kKernels>;
using Model = Generator::Model;
using Vector = Generator::Vector;

// A roundish stroke of radius ~5 cm: kernel weights sampled from cos and sin. The tests
// compare against these models directly, so how well they approximate a circle is irrelevant.
Generator::Models circle_models() {
  std::array<wiper::GaussKernel<double>, kKernels> x{};
  std::array<wiper::GaussKernel<double>, kKernels> y{};
  const double width = 20.0;
  for (std::size_t i = 0; i < kKernels; ++i) {
    const double center = static_cast<double>(i) / kKernels;
    x[i] = {0.02 * std::cos(2 * kPi * center), width * center, width};
    y[i] = {0.02 * std::sin(2 * kPi * center), width * center, width};
  }
  return {Model::create(x).value(), Model::create(y).value()};
}

wiper::TrajectoryGeneratorParameters<double> parameters(double period_s) {
  wiper::TrajectoryGeneratorParameters<double> p;
  p.oscillator.step = 0.001 / period_s;
  return p;
}

Generator make_generator(double period_s, double max_acceleration = 6.0) {
  const Generator::Models models = circle_models();
  const wiper::PlanarTransform<double> identity;
  const Vector start(models[0].evaluate(0.0), models[1].evaluate(0.0));
  wiper::TrajectoryGeneratorParameters<double> p = parameters(period_s);
  p.filter.max_acceleration = max_acceleration;
  return Generator::create(models, p, identity, start).value();
}

}  // namespace

TEST_GROUP(TrajectoryGenerator){};

TEST(TrajectoryGenerator, GoalIsTheTransformedModelAtTheOscillatorsPhase) {
  const Generator::Models models = circle_models();
  const auto h = wiper::PlanarTransform<double>::create(0.4, -0.1, 0.5, 1.1).value();
  const Vector start = h.apply(Vector(models[0].evaluate(0.0), models[1].evaluate(0.0)));
  Generator generator = Generator::create(models, parameters(2.0), h, start).value();
  double expected_phase = 0.0;
  for (int k = 0; k < 2500; ++k) {
    // The arm is exactly where the goal is: no braking, φ advances by m = dt/T.
    const auto step = generator.step(generator.goal());
    CHECK(step.ok());
    expected_phase += 0.0005;
    if (expected_phase >= 1.0) {
      expected_phase -= 1.0;
    }
    DOUBLES_EQUAL(expected_phase, step->phase, 1e-9);
    DOUBLES_EQUAL(1.0, step->braking, 0.0);
    const Vector expected =
        h.apply(Vector(models[0].evaluate(step->phase), models[1].evaluate(step->phase)));
    DOUBLES_EQUAL(expected(0), step->goal(0), 1e-15);
    DOUBLES_EQUAL(expected(1), step->goal(1), 1e-15);
  }
}

TEST(TrajectoryGenerator, HoldingTheArmFiveCentimetresOffForASecondCostsUnderOnePercent) {
  Generator generator = make_generator(1.0);
  for (int k = 0; k < 300; ++k) {
    CHECK(generator.step(generator.filter().position()).ok());
  }
  const double before = generator.phase();
  for (int k = 0; k < 1000; ++k) {
    // Someone holds the arm 5 cm away from where the stroke wants it.
    CHECK(generator.step(generator.goal() + Vector(0.05, 0.0)).ok());
  }
  double advanced = generator.phase() - before;
  if (advanced < 0) {
    advanced += 1.0;
  }
  CHECK(advanced <= 0.01);
  // Let go: within a few steps the phase runs at (nearly) full speed again.
  for (int k = 0; k < 5; ++k) {
    CHECK(generator.step(generator.goal()).ok());
  }
  const auto resumed = generator.step(generator.goal());
  CHECK(resumed.ok());
  CHECK(resumed->braking > 0.99);
}

TEST(TrajectoryGenerator, ANewTransformTakesEffectAtTheWrapWithinTheFiltersBounds) {
  Generator generator = make_generator(0.5);
  const wiper::SecondOrderFilterParameters& filter = generator.filter().parameters();
  const double alpha = filter.damping / filter.mass;
  const double beta = filter.stiffness / filter.mass;
  const auto next = wiper::PlanarTransform<double>::create(0.15, 0.05, 0.3, 1.0).value();
  // The arm follows the set-point exactly (one period late).
  Vector measured = generator.filter().position();
  Vector measured_velocity = Vector::Zero();
  Vector previous_y = measured;
  Vector previous_v = Vector::Zero();
  Vector previous_goal = generator.goal();
  int switches = 0;
  int steps_after_switch = -1;
  for (int k = 0; k < 6000; ++k) {
    if (k == 100) {
      generator.set_next_transform(next);
    }
    const auto step = generator.step(measured, measured_velocity);
    CHECK(step.ok());
    if (step->transform_switched) {
      ++switches;
      CHECK(step->wrapped);
      CHECK(k > 100);
      CHECK((step->goal - previous_goal).norm() > 0.1);  // f̃ jumped to the new copy
      steps_after_switch = 0;
    }
    // y moves at most max_speed·dt a step; ẏ changes at most by what Eq. (8) allows.
    CHECK((step->desired - previous_y).norm() <= filter.max_speed * filter.dt * (1 + 1e-9));
    const double acceleration_bound =
        beta * (previous_goal - previous_y).norm() + alpha * previous_v.norm();
    const Vector next_goal_term = step->goal - previous_goal;  // the goal moved during the step
    CHECK((step->velocity - previous_v).norm() <=
          (acceleration_bound + beta * next_goal_term.norm()) * filter.dt * 1.05 + 1e-12);
    if (steps_after_switch >= 0) {
      ++steps_after_switch;
      if (steps_after_switch == 200) {
        // Still travelling to the new copy (0.16 m at ≤ 0.5 m/s): the phase is held back.
        CHECK(step->braking < 0.01);
      }
    }
    previous_y = step->desired;
    previous_v = step->velocity;
    previous_goal = step->goal;
    measured = step->desired;
    measured_velocity = step->velocity;  // an arm on the set-point
  }
  LONGS_EQUAL(1, switches);
  CHECK_FALSE(generator.transform_pending());
  // Arrived: it wipes the new copy at full speed.
  const auto settled = generator.step(measured, measured_velocity);
  CHECK(settled.ok());
  CHECK(settled->braking > 0.9);
}

TEST(TrajectoryGenerator, RefusesANonFiniteMeasurementAndStaysPut) {
  Generator generator = make_generator(1.0);
  CHECK(generator.step(generator.goal()).ok());
  const double phase = generator.phase();
  const Vector y = generator.filter().position();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              generator.step(Vector(std::numeric_limits<double>::quiet_NaN(), 0.0)).status());
  DOUBLES_EQUAL(phase, generator.phase(), 0.0);
  DOUBLES_EQUAL(y(0), generator.filter().position()(0), 0.0);
}

TEST(TrajectoryGenerator, RefusesEmptyModelsAndBadParameters) {
  const Generator::Models empty{};
  const wiper::PlanarTransform<double> identity;
  CHECK_EQUAL(wiper::Status::empty_input,
              Generator::create(empty, parameters(1.0), identity, Vector::Zero()).status());
  CHECK_EQUAL(wiper::Status::out_of_range,
              Generator::create(circle_models(), parameters(0.0005), identity, Vector::Zero())
                  .status());  // m = 2 > 1
}

TEST(TrajectoryGenerator, TheFiltersLagIsNotATrackingErrorWhenTheArmsVelocityIsGiven) {
  // A fast stroke (0.5 s a turn): the set-point trails f̃ by (d/k)·ẏ ≈ 33 ms · 0.25 m/s. An arm
  // exactly on the set-point brakes the phase without its velocity, and not with it; an arm held
  // still 4 cm off brakes it either way. Its ≈ 8 m/s² are beyond the filter's default limit (the
  // executor would lengthen its period), so the limit is lifted here.
  Generator with_velocity = make_generator(0.5, 1e9);
  Generator without = make_generator(0.5, 1e9);
  double slowest_with = 1.0;
  double slowest_without = 1.0;
  Vector y_with = with_velocity.filter().position();
  Vector v_with = Vector::Zero();
  Vector y_without = without.filter().position();
  for (int k = 0; k < 2000; ++k) {
    const auto a = with_velocity.step(y_with, v_with);
    const auto b = without.step(y_without);
    if (k > 500) {
      slowest_with = std::fmin(slowest_with, a->braking);
      slowest_without = std::fmin(slowest_without, b->braking);
    }
    y_with = a->desired;
    v_with = a->velocity;
    y_without = b->desired;
  }
  CHECK(slowest_with > 0.999);
  CHECK(slowest_without < slowest_with);
  const Vector held = with_velocity.goal() + Vector(0.04, 0.0);
  const auto pushed = with_velocity.step(held, Vector::Zero());
  CHECK(pushed->braking < 0.01);
  const Vector bad(NAN, 0.0);
  CHECK_EQUAL(wiper::Status::non_finite_input, with_velocity.step(y_with, bad).status());
}

TEST(TrajectoryGenerator, ARestartRunsAsAFreshlyCreatedGenerator) {
  // A plan restarts its one prepared generator at every stroke: it must run step for step as
  // one created there, whatever it ran before (phase, filter, queued H).
  const Generator::Models models = circle_models();
  const auto h = wiper::PlanarTransform<double>::create(0.4, -0.1, 0.5, 1.1).value();
  const Vector start(0.31, -0.07);
  Generator fresh = Generator::create(models, parameters(2.0), h, start, 0.25).value();
  Generator reused = make_generator(2.0);
  for (int k = 0; k < 700; ++k) {
    (void)reused.step(reused.goal() + Vector(0.01, 0.0));
  }
  reused.set_next_transform(wiper::PlanarTransform<double>::create(1.0, 1.0, 0.0, 1.0).value());
  CHECK_EQUAL(wiper::Status::ok, reused.restart(h, start, 0.25));
  CHECK(!reused.transform_pending());
  Vector measured = start;
  for (int k = 0; k < 3000; ++k) {
    const auto a = fresh.step(measured);
    const auto b = reused.step(measured);
    CHECK(a.ok() && b.ok());
    CHECK(a->desired == b->desired);
    CHECK(a->phase == b->phase);
    CHECK(a->wrapped == b->wrapped);
    measured = a->desired;
  }
  CHECK_EQUAL(wiper::Status::non_finite_input, reused.restart(h, Vector(NAN, 0.0)));
  CHECK_EQUAL(wiper::Status::out_of_range, reused.restart(h, start, 1.0));
}

TEST(TrajectoryGenerator, AnEntryRunsTheModelsFromItsPhaseForwardOrBackwardAndSwitchesAtTheWrap) {
  const Generator::Models models = circle_models();
  const auto h = wiper::PlanarTransform<double>::create(0.4, -0.1, 0.5, 1.1).value();
  const wiper::StrokeEntry<double> reversed{0.7, true};
  const wiper::StrokeEntry<double> forward{0.3, false};
  Generator generator = make_generator(2.0);
  CHECK_EQUAL(wiper::Status::ok, generator.restart(h, h.apply(Vector(0.0, 0.0)), 0.0, reversed));
  generator.set_next_transform(h, forward);
  int wraps = 0;
  for (int k = 1; k <= 6000; ++k) {
    const auto step = generator.step(generator.goal());  // no braking: φ = k·0.0005 mod 1
    CHECK(step.ok());
    DOUBLES_EQUAL(0.0, std::fmod(step->phase - k * 0.0005 + 1000.5, 1.0) - 0.5, 1e-9);  // mod 1
    wraps += step->wrapped ? 1 : 0;
    // ψ = entry ∓ φ, evaluated afresh (a binary search for the window, where the generator's
    // hints walk backwards on the reversed stroke).
    const double psi =
        wraps == 0 ? std::fmod(1.7 - step->phase, 1.0) : std::fmod(0.3 + step->phase, 1.0);
    const Vector expected = h.apply(Vector(models[0].evaluate(psi), models[1].evaluate(psi)));
    // To the cutoff's step: a kernel exactly at the window's edge (ψ on a centre, rounded
    // either way) is in or out, w·exp(−½·cutoff²) ≈ 10⁻⁷ m here.
    DOUBLES_EQUAL(expected(0), step->goal(0), 1e-6);
    DOUBLES_EQUAL(expected(1), step->goal(1), 1e-6);
  }
  CHECK(wraps >= 2);
  CHECK_EQUAL(wiper::Status::out_of_range,
              generator.restart(h, Vector(0.0, 0.0), 0.0, wiper::StrokeEntry<double>{1.0, false}));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              generator.restart(
                  h, Vector(0.0, 0.0), 0.0,
                  wiper::StrokeEntry<double>{std::numeric_limits<double>::quiet_NaN(), false}));
  CHECK(generator.entry().phase == 0.3);  // nothing changed by a refusal
}
