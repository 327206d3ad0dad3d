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
