#include "algo/control/torque_limiter.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

using Limiter = wiper::TorqueLimiter<double, 3>;
using V = Limiter::Vector;

}  // namespace

TEST_GROUP(TorqueLimiter){};

TEST(TorqueLimiter, RampsFromZeroByTheStepAndStopsAtTheMaximum) {
  Limiter limiter = Limiter::create(V(10.0, 5.0, 2.0), 1.0).value();
  wiper::TorqueLimitReport report;
  const V request(100.0, -3.5, 0.25);
  for (int cycle = 1; cycle <= 12; ++cycle) {
    CHECK_EQUAL(wiper::Status::ok, limiter.limit(request, report));
    DOUBLES_EQUAL(std::fmin(10.0, cycle), limiter.output()(0), 1e-12);  // ramp, then clamp
    DOUBLES_EQUAL(-std::fmin(3.5, cycle), limiter.output()(1), 1e-12);  // ramp to the request
    DOUBLES_EQUAL(0.25, limiter.output()(2), 1e-12);                    // within one step
    CHECK(report.magnitude_limited);
    CHECK_EQUAL(cycle <= 9, report.rate_limited);  // the 10th step is exactly 1 N·m
  }
}

TEST(TorqueLimiter, KeepingTheDirectionScalesTheWholeStepByWhatItsLargestJointAllows) {
  using wiper::RateLimit;
  Limiter limiter = Limiter::create(V(10.0, 5.0, 2.0), 1.0).value();
  wiper::TorqueLimitReport report;
  const V request(100.0, -3.5, 0.25);
  const V clamped(10.0, -3.5, 0.25);  // joint 0 at its maximum
  for (int cycle = 1; cycle <= 12; ++cycle) {
    CHECK_EQUAL(wiper::Status::ok, limiter.limit(request, report, RateLimit::keep_direction));
    // Every joint the same fraction of the way (1 N·m of joint 0's 10 a cycle): the torque
    // points where the request does.
    const V expected = clamped * std::fmin(1.0, cycle / 10.0);
    CHECK(limiter.output().isApprox(expected, 1e-12));
    CHECK(report.magnitude_limited);
    CHECK_EQUAL(cycle <= 9, report.rate_limited);  // the 10th step is exactly 1 N·m
  }
  // From (4, -4, 0), a step (0.2, -2, 0) is four times joint 1's 0.5: a quarter of it in each,
  // where joint by joint joint 0 would take all of its 0.2.
  CHECK_EQUAL(wiper::Status::ok, limiter.restart_from(V(4.0, -4.0, 0.0)));
  Limiter slow = Limiter::create(V(10.0, 10.0, 10.0), 0.5).value();
  CHECK_EQUAL(wiper::Status::ok, slow.restart_from(V(4.0, -4.0, 0.0)));
  CHECK_EQUAL(wiper::Status::ok, slow.limit(V(4.2, -6.0, 0.0), report, RateLimit::keep_direction));
  CHECK(slow.output().isApprox(V(4.05, -4.5, 0.0), 1e-12));
  CHECK(report.rate_limited);
  CHECK_EQUAL(wiper::Status::ok, slow.limit(V(4.1, -4.6, 0.0), report, RateLimit::keep_direction));
  CHECK(slow.output().isApprox(V(4.1, -4.6, 0.0), 1e-12));  // within one step: taken as asked
  CHECK(!report.rate_limited);
}

TEST(TorqueLimiter, RestartsFromTheAppliedTorqueAndRefusesNonFinite) {
  Limiter limiter = Limiter::create(V(10.0, 10.0, 10.0), 0.5).value();
  wiper::TorqueLimitReport report;
  CHECK_EQUAL(wiper::Status::ok, limiter.restart_from(V(4.0, -4.0, 0.0)));
  CHECK_EQUAL(wiper::Status::ok, limiter.limit(V(4.2, -6.0, 0.0), report));
  CHECK(limiter.output().isApprox(V(4.2, -4.5, 0.0)));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              limiter.limit(V(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), report));
  CHECK(limiter.output().isApprox(V(4.2, -4.5, 0.0)));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              limiter.restart_from(V(0.0, std::numeric_limits<double>::infinity(), 0.0)));
  CHECK_EQUAL(wiper::Status::out_of_range, Limiter::create(V(1.0, 0.0, 1.0), 1.0).status());
  CHECK_EQUAL(wiper::Status::out_of_range, Limiter::create(V(1.0, 1.0, 1.0), 0.0).status());
  CHECK_EQUAL(wiper::Status::non_finite_input,
              Limiter::create(V(1.0, 1.0, 1.0), std::numeric_limits<double>::quiet_NaN()).status());
}
