#include "algo/primitives/ijspeert_oscillator.hpp"

#include <cmath>
#include <limits>

#include "algo/primitives/phase_oscillator.hpp"
#include "unit_test.hpp"

namespace {

using Oscillator = wiper::IjspeertOscillator<double>;

// The parameters of Fig. 1: E₀ = 0.5, k = 2π, μ = 10, α_u = 200.
wiper::IjspeertParameters<double> figure_one() {
  return {};
}

Oscillator started_at_energy(double energy) {
  // All energy in z at u = 0: E = z²/2.
  return Oscillator::create(figure_one(), std::sqrt(2.0 * energy), 0.0).value();
}

double phase_distance(double from, double to) {
  double d = to - from;
  d -= std::floor(d + 0.5);  // shortest signed distance on the circle
  return d;
}

void converges_to_the_limit_cycle_from(double start_energy) {
  Oscillator oscillator = started_at_energy(start_energy);
  for (int k = 0; k < 5000; ++k) {
    CHECK(oscillator.step(0.0) == wiper::Status::ok);
  }
  DOUBLES_EQUAL(0.5, oscillator.energy(), 1e-3);
}

}  // namespace

TEST_GROUP(IjspeertOscillator){};

TEST(IjspeertOscillator, EnergyConvergesToTheTargetFromInside) {
  converges_to_the_limit_cycle_from(0.05);  // Fig. 1, inner spiral
}

TEST(IjspeertOscillator, EnergyConvergesToTheTargetFromOutside) {
  converges_to_the_limit_cycle_from(2.0);  // Fig. 1, outer spiral
}

TEST(IjspeertOscillator, OnTheLimitCycleThePhaseTurnsOncePerSecond) {
  Oscillator oscillator = started_at_energy(0.5);
  const double start = oscillator.phase();
  for (int k = 0; k < 250; ++k) {
    CHECK(oscillator.step(0.0) == wiper::Status::ok);
  }
  DOUBLES_EQUAL(0.25, phase_distance(start, oscillator.phase()), 1e-3);  // k = 2π: T = 1 s
}

// Fig. 2: an infinite stop signal at t = 0. The sawtooth phase stops at once (see
// PhaseOscillator tests); this one keeps turning until ż reaches zero.
TEST(IjspeertOscillator, KeepsTurningAfterAFullStopSignalByUpToHalfARotation) {
  double largest_travel = 0.0;
  for (int start_step = 0; start_step < 1000; start_step += 125) {  // 8 points on the cycle
    Oscillator oscillator = started_at_energy(0.5);
    for (int k = 0; k < start_step; ++k) {
      CHECK(oscillator.step(0.0) == wiper::Status::ok);
    }
    const double stopped_at = oscillator.phase();
    double previous = stopped_at;
    double travel = 0.0;
    for (int k = 0; k < 3000; ++k) {
      CHECK(oscillator.step(std::numeric_limits<double>::infinity()) == wiper::Status::ok);
      travel += phase_distance(previous, oscillator.phase());
      previous = oscillator.phase();
    }
    // It has come to rest by now ...
    const double rested = oscillator.phase();
    CHECK(oscillator.step(std::numeric_limits<double>::infinity()) == wiper::Status::ok);
    CHECK(std::fabs(phase_distance(rested, oscillator.phase())) < 1e-6);
    // ... and never more than half a rotation from where it was stopped.
    CHECK(std::fabs(travel) <= 0.5 + 1e-9);
    largest_travel = std::fmax(largest_travel, std::fabs(travel));
  }
  // It does move on: the braking is not immediate (Fig. 2 a).
  CHECK(largest_travel > 0.1);
}

TEST(IjspeertOscillator, RefusesBadInput) {
  wiper::IjspeertParameters<double> parameters = figure_one();
  parameters.frequency = 0.0;
  CHECK_EQUAL(wiper::Status::out_of_range, Oscillator::create(parameters, 1.0, 0.0).status());
  parameters = figure_one();
  CHECK_EQUAL(
      wiper::Status::non_finite_input,
      Oscillator::create(parameters, std::numeric_limits<double>::quiet_NaN(), 0.0).status());
  Oscillator oscillator = started_at_energy(0.5);
  const double z = oscillator.z();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              oscillator.step(std::numeric_limits<double>::quiet_NaN()));
  DOUBLES_EQUAL(z, oscillator.z(), 0.0);
}
