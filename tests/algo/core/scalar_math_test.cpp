#include "algo/core/scalar_math.hpp"

#include <cmath>

#include "unit_test.hpp"

TEST_GROUP(ScalarMath){};

TEST(ScalarMath, FloatKernelExponentialIsWithinTwoUlps) {
  double worst = 0.0;
  for (double x = -87.0; x <= 0.0; x += 0.00937) {
    const float xf = static_cast<float>(x);
    const double exact = std::exp(static_cast<double>(xf));
    const double relative =
        std::fabs(static_cast<double>(wiper::exp_nonpositive(xf)) - exact) / exact;
    worst = std::fmax(worst, relative);
  }
  DOUBLES_EQUAL(0.0, worst, 3e-7);
  DOUBLES_EQUAL(1.0, static_cast<double>(wiper::exp_nonpositive(0.0f)), 3e-7);
  DOUBLES_EQUAL(0.0, static_cast<double>(wiper::exp_nonpositive(-100.0f)), 0.0);
}

TEST(ScalarMath, DoubleKernelExponentialIsWithinFourPartsInAQuadrillion) {
  double worst = 0.0;
  for (double x = -700.0; x <= 0.0; x += 0.0731) {
    const double exact = std::exp(x);
    worst = std::fmax(worst, std::fabs(wiper::exp_nonpositive(x) - exact) / exact);
  }
  DOUBLES_EQUAL(0.0, worst, 4e-15);
  DOUBLES_EQUAL(1.0, wiper::exp_nonpositive(0.0), 4e-15);
  DOUBLES_EQUAL(0.0, wiper::exp_nonpositive(-800.0), 0.0);
}

TEST(ScalarMath, IntegerPowerBySquaringIsRepeatedMultiplication) {
  for (int n = 0; n <= 12; ++n) {
    double expected = 1.0;
    for (int i = 0; i < n; ++i) {
      expected *= 1.37;
    }
    DOUBLES_EQUAL(expected, wiper::integer_power(1.37, n), 1e-12 * expected);
  }
}

TEST(ScalarMath, SineAndCosineWithoutLibmMatchLibmToAFewUlps) {
  double worst = 0.0;
  for (double a = -40.0; a <= 40.0; a += 0.01234567) {
    double sine = 0.0;
    double cosine = 0.0;
    wiper::sin_cos(a, sine, cosine);
    worst = std::fmax(worst, std::fabs(sine - std::sin(a)));
    worst = std::fmax(worst, std::fabs(cosine - std::cos(a)));
  }
  DOUBLES_EQUAL(0.0, worst, 1e-15);
  double sine = 1.0;
  double cosine = 0.0;
  wiper::sin_cos(0.0, sine, cosine);
  DOUBLES_EQUAL(0.0, sine, 0.0);
  DOUBLES_EQUAL(1.0, cosine, 0.0);
}

TEST(ScalarMath, FloatSineAndCosineWithoutLibmAreWithinAQuarterMillionth) {
  // Against the double reference (itself within 1e-15 of libm above), over the joints' range
  // and well past it, through every quadrant boundary.
  double worst = 0.0;
  for (double a = -1000.0; a <= 1000.0; a += 0.0123457) {
    const auto angle = static_cast<float>(a);
    float sine = 0.0f;
    float cosine = 0.0f;
    wiper::sin_cos(angle, sine, cosine);
    double exact_sine = 0.0;
    double exact_cosine = 0.0;
    wiper::sin_cos(static_cast<double>(angle), exact_sine, exact_cosine);
    worst = std::fmax(worst, std::fabs(static_cast<double>(sine) - exact_sine));
    worst = std::fmax(worst, std::fabs(static_cast<double>(cosine) - exact_cosine));
  }
  CHECK_TEXT(worst < 2.5e-7, "within 2.5e-7");
  for (const float quarter : {0.0f, 1.5707964f, 3.1415927f, -1.5707964f}) {
    float sine = 0.0f;
    float cosine = 0.0f;
    wiper::sin_cos(quarter, sine, cosine);
    DOUBLES_EQUAL(std::sin(static_cast<double>(quarter)), sine, 2.5e-7);
    DOUBLES_EQUAL(std::cos(static_cast<double>(quarter)), cosine, 2.5e-7);
  }
}
