#include "algo/primitives/second_order_filter.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

using Filter1 = wiper::SecondOrderFilter<double, 1>;
using Filter2 = wiper::SecondOrderFilter<double, 2>;

wiper::SecondOrderFilterParameters unlimited(double damping, double stiffness) {
  wiper::SecondOrderFilterParameters p;
  p.damping = damping;
  p.stiffness = stiffness;
  p.mass = 1.0;
  p.max_speed = 1e9;
  p.max_acceleration = 1e9;
  return p;
}

}  // namespace

TEST_GROUP(SecondOrderFilter){};

TEST(SecondOrderFilter, StepResponseIsTheCriticallyDampedSolution) {
  // Eq. (8) with α = 2ω, β = ω² from rest at 0 towards 1: y(t) = 1 − (1 + ωt)·e^(−ωt).
  const double omega = 60.0;
  Filter1 filter =
      Filter1::create(unlimited(2 * omega, omega * omega), Filter1::Vector(0.0)).value();
  for (int k = 1; k <= 300; ++k) {
    CHECK(filter.step(Filter1::Vector(1.0)) == wiper::Status::ok);
    const double t = k * 0.001;
    const double expected = 1.0 - (1.0 + omega * t) * std::exp(-omega * t);
    DOUBLES_EQUAL(expected, filter.position()(0), 1e-12);
    DOUBLES_EQUAL(omega * omega * t * std::exp(-omega * t), filter.velocity()(0), 1e-9);
  }
}

TEST(SecondOrderFilter, StepResponseIsTheUnderdampedSolution) {
  // ζ = 0.2, ω = 30: y(t) = 1 − e^(−ζωt)(cos ω_d t + ζ/√(1−ζ²)·sin ω_d t).
  const double omega = 30.0;
  const double zeta = 0.2;
  const double omega_d = omega * std::sqrt(1 - zeta * zeta);
  Filter1 filter =
      Filter1::create(unlimited(2 * zeta * omega, omega * omega), Filter1::Vector(0.0)).value();
  for (int k = 1; k <= 500; ++k) {
    CHECK(filter.step(Filter1::Vector(1.0)) == wiper::Status::ok);
    const double t = k * 0.001;
    const double expected = 1.0 - std::exp(-zeta * omega * t) *
                                      (std::cos(omega_d * t) +
                                       zeta / std::sqrt(1 - zeta * zeta) * std::sin(omega_d * t));
    DOUBLES_EQUAL(expected, filter.position()(0), 1e-12);
  }
}

TEST(SecondOrderFilter, StaysStableAtAControlPeriodFarTooLongForEuler) {
  // ω·dt = 6: explicit Euler would diverge; the exact discretisation settles.
  wiper::SecondOrderFilterParameters p = unlimited(120.0, 3600.0);
  p.dt = 0.1;
  Filter1 filter = Filter1::create(p, Filter1::Vector(0.0)).value();
  for (int k = 0; k < 100; ++k) {
    CHECK(filter.step(Filter1::Vector(1.0)) == wiper::Status::ok);
    CHECK(std::fabs(filter.position()(0)) < 2.0);
  }
  DOUBLES_EQUAL(1.0, filter.position()(0), 1e-9);
}

TEST(SecondOrderFilter, AccelerationLimitBoundsEveryStepAndTheJumpIsStillReached) {
  // A 5 cm jump of the goal (an H switch): unlimited, Eq. (8) starts at β·0.05 = 180 m/s².
  wiper::SecondOrderFilterParameters p;  // defaults: 60 rad/s, 0.5 m/s, 6 m/s²
  Filter2 filter = Filter2::create(p, Filter2::Vector(0.0, 0.0)).value();
  const Filter2::Vector jump(0.03, 0.04);
  Filter2::Vector velocity = filter.velocity();
  double peak = 0.0;
  for (int k = 0; k < 1000; ++k) {
    CHECK(filter.step(jump) == wiper::Status::ok);
    const double change = (filter.velocity() - velocity).norm() / p.dt;
    CHECK(change <= p.max_acceleration * (1 + 1e-9));
    peak = std::fmax(peak, change);
    velocity = filter.velocity();
  }
  DOUBLES_EQUAL(p.max_acceleration, peak, 1e-9);  // the limit was reached, not avoided
  DOUBLES_EQUAL(0.03, filter.position()(0), 1e-6);
  DOUBLES_EQUAL(0.04, filter.position()(1), 1e-6);
  DOUBLES_EQUAL(0.0, filter.velocity().norm(), 1e-6);
  // A bad limit is refused.
  p.max_acceleration = 0.0;
  CHECK_EQUAL(wiper::Status::out_of_range, Filter2::create(p, jump).status());
  p.max_acceleration = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, Filter2::create(p, jump).status());
}

TEST(SecondOrderFilter, SpeedLimitBoundsEveryStep) {
  wiper::SecondOrderFilterParameters p;  // defaults: 60 rad/s, 0.5 m/s
  Filter2 filter = Filter2::create(p, Filter2::Vector(0.0, 0.0)).value();
  const Filter2::Vector far(0.6, -0.8);  // a 1 m jump of the goal
  Filter2::Vector previous = filter.position();
  for (int k = 0; k < 3000; ++k) {
    CHECK(filter.step(far) == wiper::Status::ok);
    CHECK((filter.position() - previous).norm() <= p.max_speed * p.dt * (1 + 1e-12));
    CHECK(filter.velocity().norm() <= p.max_speed * (1 + 1e-12));
    previous = filter.position();
  }
  DOUBLES_EQUAL(0.6, filter.position()(0), 1e-6);
  DOUBLES_EQUAL(-0.8, filter.position()(1), 1e-6);
}

TEST(SecondOrderFilter, RefusesBadInputAndKeepsItsState) {
  wiper::SecondOrderFilterParameters p;
  p.mass = 0.0;
  CHECK_EQUAL(wiper::Status::out_of_range, Filter1::create(p, Filter1::Vector(0.0)).status());
  p = {};
  p.dt = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, Filter1::create(p, Filter1::Vector(0.0)).status());
  p = {};
  CHECK_EQUAL(
      wiper::Status::non_finite_input,
      Filter1::create(p, Filter1::Vector(std::numeric_limits<double>::infinity())).status());
  Filter1 filter = Filter1::create(p, Filter1::Vector(0.25)).value();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              filter.step(Filter1::Vector(std::numeric_limits<double>::quiet_NaN())));
  DOUBLES_EQUAL(0.25, filter.position()(0), 0.0);
  DOUBLES_EQUAL(0.0, filter.velocity()(0), 0.0);
}
