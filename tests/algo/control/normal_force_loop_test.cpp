#include "algo/control/normal_force_loop.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

using Loop = wiper::NormalForceLoop<double>;
using Gains = wiper::NormalForceLoopGains<double>;
using wiper::Status;

Gains gains(double kp, double ki) {
  Gains g;
  g.proportional = kp;
  g.integral_per_s = ki;
  return g;
}

}  // namespace

TEST_GROUP(NormalForceLoop){};

TEST(NormalForceLoop, ProportionalAndIntegralActOnTheErrorInContact) {
  Loop loop = Loop::create(gains(2.0, 30.0), 0.001).value();
  // 10 N wanted, 8 N felt: 2·2 + 30·2·0.001 the first tick, the integral growing after.
  wiper::NormalForceCorrection<double> c = loop.update(10.0, 8.0);
  CHECK(c.in_contact);
  CHECK(!c.saturated);
  DOUBLES_EQUAL(4.0 + 0.06, c.force_n, 1e-12);
  c = loop.update(10.0, 8.0);
  DOUBLES_EQUAL(4.0 + 0.12, c.force_n, 1e-12);
  // Off the table (below a fifth of the set-point) the integral holds, no proportional part.
  c = loop.update(10.0, 1.0);
  CHECK(!c.in_contact);
  DOUBLES_EQUAL(0.12, c.force_n, 1e-12);
  DOUBLES_EQUAL(0.12, loop.integral(), 1e-12);
  // No set-point: nothing, and the integral is dropped.
  c = loop.update(0.0, 5.0);
  DOUBLES_EQUAL(0.0, c.force_n, 0.0);
  DOUBLES_EQUAL(0.0, loop.integral(), 0.0);
}

TEST(NormalForceLoop, TheCorrectionStopsAtItsBoundWithoutWindingUp) {
  Loop loop = Loop::create(gains(2.0, 30.0), 0.001).value();
  wiper::NormalForceCorrection<double> c{};
  for (int k = 0; k < 5000; ++k) {
    c = loop.update(10.0, 3.0);  // the table gives way: 7 N short for 5 s
  }
  CHECK(c.saturated);
  DOUBLES_EQUAL(5.0, c.force_n, 1e-12);  // half the set-point
  DOUBLES_EQUAL(5.0, loop.integral(), 1e-12);
  // Back at the set-point the integral unwinds from its bound, not from 5 s of error.
  c = loop.update(10.0, 12.0);
  DOUBLES_EQUAL(-4.0 + 5.0 - 0.06, c.force_n, 1e-12);
}

TEST(NormalForceLoop, AConstantDisturbanceIsRemovedByTheIntegral) {
  // A quasi-static contact, F = F_command − 1.5 N, measured exactly a tick later (a proportional
  // gain beyond 1 would ring on so direct a feedback; the arm's contact filters it): the
  // command converges to F_d + 1.5 N and the force to F_d.
  Loop loop = Loop::create(gains(0.5, 30.0), 0.001).value();
  double force = 0.0;
  double command = 10.0;
  for (int k = 0; k < 3000; ++k) {
    force = command - 1.5;
    command = 10.0 + loop.update(10.0, force).force_n;
  }
  DOUBLES_EQUAL(10.0, force, 1e-6);
}

TEST(NormalForceLoop, BadGainsAreRefused) {
  CHECK_EQUAL(Status::out_of_range, Loop::create(gains(-1.0, 0.0), 0.001).status());
  CHECK_EQUAL(Status::non_finite_input,
              Loop::create(gains(std::numeric_limits<double>::quiet_NaN(), 0.0), 0.001).status());
  Gains g = gains(1.0, 1.0);
  g.correction_max = 1.5;
  CHECK_EQUAL(Status::out_of_range, Loop::create(g, 0.001).status());
  CHECK_EQUAL(Status::out_of_range, Loop::create(gains(1.0, 1.0), 0.0).status());
  CHECK(Loop::create(gains(0.0, 0.0), 0.001).ok());  // feed-forward alone
}
