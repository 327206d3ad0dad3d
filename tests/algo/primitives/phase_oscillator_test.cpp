#include "algo/primitives/phase_oscillator.hpp"

#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

template <typename Scalar>
wiper::PhaseOscillator<Scalar> make_oscillator(Scalar step, Scalar initial_phase = Scalar(0)) {
  wiper::PhaseOscillatorParameters<Scalar> parameters;
  parameters.step = step;
  return wiper::PhaseOscillator<Scalar>::create(parameters, initial_phase).value();
}

// Without error φ_k = k·m (mod 1) and the wrap comes once per 1/m steps.
template <typename Scalar>
void advances_by_m_and_wraps_once_per_period(double tolerance) {
  auto oscillator = make_oscillator<Scalar>(Scalar(0.001));
  int wraps = 0;
  int wrap_step = -1;
  for (int k = 1; k <= 2500; ++k) {
    const auto step = oscillator.step(Scalar(0));
    CHECK(step.ok());
    DOUBLES_EQUAL(1.0, static_cast<double>(step->braking), 0.0);
    const double expected = std::fmod(k * 0.001, 1.0);
    // Near the wrap the expected value may sit on either side of 1 by rounding.
    const double difference = std::fabs(static_cast<double>(step->phase) - expected);
    CHECK(difference < tolerance || std::fabs(difference - 1.0) < tolerance);
    if (step->wrapped) {
      ++wraps;
      CHECK(static_cast<double>(step->phase) < 0.001 + tolerance);
      if (wrap_step < 0) {
        wrap_step = k;
      }
    }
  }
  LONGS_EQUAL(2, wraps);
  CHECK(wrap_step >= 999 && wrap_step <= 1001);
}

}  // namespace

TEST_GROUP(PhaseOscillator){};

TEST(PhaseOscillator, AdvancesByTheStepAndWrapsOncePerPeriodInDouble) {
  advances_by_m_and_wraps_once_per_period<double>(1e-9);
}

TEST(PhaseOscillator, AdvancesByTheStepAndWrapsOncePerPeriodInFloat) {
  advances_by_m_and_wraps_once_per_period<float>(2e-4);
}

TEST(PhaseOscillator, BrakingFollowsEquationFour) {
  auto oscillator = make_oscillator<double>(0.001);
  const double alpha = oscillator.parameters().braking_gain;
  const int order = oscillator.parameters().braking_order;
  const double errors[] = {0.0, 0.001, 0.005, 0.0125, 0.02, 0.05, 0.3};
  for (double error : errors) {
    const double expected = 1.0 / (1.0 + std::pow(alpha * error, order));
    const double before = oscillator.phase();
    const auto step = oscillator.step(error);
    CHECK(step.ok());
    DOUBLES_EQUAL(expected, step->braking, 1e-12);
    DOUBLES_EQUAL(before + 0.001 * expected, step->phase, 1e-12);
  }
}

TEST(PhaseOscillator, HaltsAtOnceOnAFullStopSignal) {
  // Fig. 2 b: from the first step of an infinite error, the phase does not move.
  auto oscillator = make_oscillator<double>(0.001, 0.3);
  for (int k = 0; k < 1000; ++k) {
    const auto step = oscillator.step(std::numeric_limits<double>::infinity());
    CHECK(step.ok());
    DOUBLES_EQUAL(0.0, step->braking, 0.0);
    DOUBLES_EQUAL(0.3, step->phase, 0.0);
    CHECK_FALSE(step->wrapped);
  }
}

TEST(PhaseOscillator, AFiveCentimetrePushForASecondCostsUnderOnePercentOfAPeriod) {
  auto oscillator = make_oscillator<float>(0.001f, 0.5f);
  for (int k = 0; k < 1000; ++k) {
    CHECK(oscillator.step(0.05f).ok());
  }
  const double advanced = static_cast<double>(oscillator.phase()) - 0.5;
  CHECK(advanced >= 0.0);
  CHECK(advanced <= 0.01);
  // Released, it runs at full speed again.
  const float before = oscillator.phase();
  CHECK(oscillator.step(0.0f).ok());
  DOUBLES_EQUAL(0.001, static_cast<double>(oscillator.phase() - before), 1e-6);
}

TEST(PhaseOscillator, RefusesBadParameters) {
  wiper::PhaseOscillatorParameters<double> parameters;
  parameters.step = 0.0;
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::PhaseOscillator<double>::create(parameters).status());
  parameters.step = 1.0;
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::PhaseOscillator<double>::create(parameters).status());
  parameters.step = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              wiper::PhaseOscillator<double>::create(parameters).status());
  parameters.step = 0.001;
  parameters.braking_order = 0;
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::PhaseOscillator<double>::create(parameters).status());
  parameters.braking_order = 2;
  parameters.braking_gain = -1.0;
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::PhaseOscillator<double>::create(parameters).status());
  parameters.braking_gain = std::numeric_limits<double>::infinity();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              wiper::PhaseOscillator<double>::create(parameters).status());
  parameters.braking_gain = 80.0;
  CHECK_EQUAL(wiper::Status::out_of_range,
              wiper::PhaseOscillator<double>::create(parameters, 1.0).status());
  CHECK_TRUE(wiper::PhaseOscillator<double>::create(parameters, 0.999).ok());
}

TEST(PhaseOscillator, RefusesNanAndNegativeErrorsWithoutMoving) {
  auto oscillator = make_oscillator<double>(0.001, 0.25);
  CHECK_EQUAL(wiper::Status::non_finite_input,
              oscillator.step(std::numeric_limits<double>::quiet_NaN()).status());
  CHECK_EQUAL(wiper::Status::out_of_range, oscillator.step(-0.01).status());
  DOUBLES_EQUAL(0.25, oscillator.phase(), 0.0);
}
