#include "algo/core/fixed_point.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "algo/primitives/trajectory_generator.hpp"
#include "unit_test.hpp"

namespace {

using Q = wiper::Q7_24;
constexpr double kUlp = 1.0 / (1 << 24);
constexpr double kPi = 3.14159265358979323846;

double d(Q q) {
  return static_cast<double>(q);
}

}  // namespace

TEST_GROUP(FixedPoint){};

TEST(FixedPoint, ArithmeticMatchesDoubleToHalfAUnit) {
  const double values[] = {-100.0, -3.75, -1.0, -0.0123, 0.0, 1e-6, 0.5, 2.0, 7.125, 90.0};
  for (double a : values) {
    DOUBLES_EQUAL(a, d(Q(a)), 0.5 * kUlp);
    for (double b : values) {
      if (std::fabs(a + b) < 127.0 && std::fabs(a - b) < 127.0) {
        DOUBLES_EQUAL(a + b, d(Q(a) + Q(b)), kUlp);
        DOUBLES_EQUAL(a - b, d(Q(a) - Q(b)), kUlp);
      }
      if (std::fabs(a * b) < 127.0) {
        // Both inputs are off by up to half a unit; the product rounds once more.
        DOUBLES_EQUAL(a * b, d(Q(a) * Q(b)), 0.5 * kUlp * (std::fabs(a) + std::fabs(b) + 1) + kUlp);
      }
      if (b != 0.0 && std::fabs(a / b) < 127.0 && std::fabs(b) > 0.01) {
        DOUBLES_EQUAL(a / b, d(Q(a) / Q(b)),
                      kUlp + 0.5 * kUlp * (1 / std::fabs(b) + std::fabs(a) / (b * b)));
      }
    }
  }
}

TEST(FixedPoint, SaturatesInsteadOfWrapping) {
  CHECK(Q::max() + Q(1.0) == Q::max());
  CHECK(Q::lowest() - Q(1.0) == Q::lowest());
  CHECK(-Q::lowest() == Q::max());
  CHECK(Q(100.0) * Q(100.0) == Q::max());
  CHECK(Q(-100.0) * Q(100.0) == Q::lowest());
  CHECK(Q(1.0) / Q(0.0) == Q::max());
  CHECK(Q(-1.0) / Q(0.0) == Q::lowest());
  CHECK(Q(0.0) / Q(0.0) == Q(0.0));
  CHECK(Q(1e9) == Q::max());
  CHECK(Q(std::numeric_limits<double>::quiet_NaN()) == Q(0.0));
}

TEST(FixedPoint, ExponentialWithinTwoTenthsOfAMillionth) {
  double worst = 0.0;
  for (double x = -18.0; x <= 0.0; x += 0.0137) {
    worst = std::fmax(worst, std::fabs(d(exp(Q(x))) - std::exp(x)));
  }
  DOUBLES_EQUAL(0.0, worst, 2e-7);
  DOUBLES_EQUAL(1.0, d(exp(Q(0.0))), 2e-7);
  DOUBLES_EQUAL(std::exp(3.5), d(exp(Q(3.5))), 1e-4);
  CHECK(exp(Q(10.0)) == Q::max());  // e^10 > 128
  CHECK(exp(Q(-40.0)) == Q(0.0));
}

TEST(FixedPoint, SquareRootIsTheIntegerRoot) {
  const double values[] = {1e-6, 0.0004, 0.25, 1.0, 2.0, 50.0, 127.0};
  for (double v : values) {
    DOUBLES_EQUAL(std::sqrt(d(Q(v))), d(sqrt(Q(v))), kUlp);
  }
  CHECK(sqrt(Q(-1.0)) == Q(0.0));
}

namespace {

constexpr std::size_t kKernels = 20;
template <typename Scalar>
using Generator = wiper::TrajectoryGenerator<Scalar, 2, kKernels>;

// A stroke like the paper's roundish one: 12 cm wide, a second harmonic on x.
typename Generator<double>::Models stroke_models() {
  std::array<wiper::GaussKernel<double>, kKernels> x{};
  std::array<wiper::GaussKernel<double>, kKernels> y{};
  const double width = 24.0;
  for (std::size_t i = 0; i < kKernels; ++i) {
    const double c = static_cast<double>(i) / kKernels;
    x[i] = {0.04 * std::cos(2 * kPi * c) + 0.01 * std::cos(4 * kPi * c), width * c, width};
    y[i] = {0.03 * std::sin(2 * kPi * c), width * c, width};
  }
  return {Generator<double>::Model::create(x).value(), Generator<double>::Model::create(y).value()};
}

template <typename Scalar>
Generator<Scalar> make_generator(const typename Generator<double>::Models& models) {
  typename Generator<Scalar>::Models converted{
      Generator<Scalar>::Model::converted_from(models[0]).value(),
      Generator<Scalar>::Model::converted_from(models[1]).value()};
  wiper::TrajectoryGeneratorParameters<Scalar> parameters;
  parameters.oscillator.step = Scalar(0.001);  // T = 1 s
  const wiper::PlanarTransform<Scalar> h =
      wiper::PlanarTransform<Scalar>::create(0.3, -0.2, 0.4, 1.1).value();
  const typename Generator<Scalar>::Vector start = h.apply(typename Generator<Scalar>::Vector(
      converted[0].evaluate(Scalar(0)), converted[1].evaluate(Scalar(0))));
  return Generator<Scalar>::create(converted, parameters, h, start).value();
}

}  // namespace

TEST(FixedPoint, GeneratorFollowsTheFloatResultOverTenPeriods) {
  const auto models = stroke_models();
  auto floating = make_generator<float>(models);
  auto fixed = make_generator<Q>(models);
  Eigen::Vector2f measured_float = floating.filter().position();
  Generator<Q>::Vector measured_fixed = fixed.filter().position();
  double worst = 0.0;
  float low = 1e9f;
  float high = -1e9f;
  int wraps_float = 0;
  int wraps_fixed = 0;
  for (int k = 0; k < 10'000; ++k) {
    const auto a = floating.step(measured_float);
    const auto b = fixed.step(measured_fixed);
    CHECK(a.ok() && b.ok());
    wraps_float += a->wrapped ? 1 : 0;
    wraps_fixed += b->wrapped ? 1 : 0;
    for (int i = 0; i < 2; ++i) {
      worst = std::fmax(worst, std::fabs(static_cast<double>(a->desired(i)) - d(b->desired(i))));
    }
    low = std::fmin(low, a->desired(0));
    high = std::fmax(high, a->desired(0));
    measured_float = a->desired;  // the arm follows its set-point
    measured_fixed = b->desired;
  }
  const double amplitude = 0.5 * static_cast<double>(high - low);
  CHECK(amplitude > 0.03);
  LONGS_EQUAL(wraps_float, wraps_fixed);
  DOUBLES_EQUAL(0.0, worst / amplitude, 1e-3);
}

TEST(FixedPoint, FloorRoundsTowardsMinusInfinity) {
  for (const double x : {2.75, 2.0, 0.0, -0.25, -2.0, -2.25, 127.5, -128.0}) {
    DOUBLES_EQUAL(std::floor(x), d(floor(Q(x))), 0.0);
  }
}
