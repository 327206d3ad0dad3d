#include "algo/primitives/kernel_fit.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "unit_test.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kFitSamples = 250;  // every 4th of the 1 kHz period
constexpr std::size_t kCheckSamples = 1000;

using Fit = wiper::KernelFit<double, 32>;
using Model = Fit::Model;

// The synthetic stroke: x = 0.10·cos 2πt + 0.02·cos 6πt, y = 0.05·sin 4πt, T = 1 s.
double synthetic_x(double t) {
  return 0.10 * std::cos(2 * kPi * t) + 0.02 * std::cos(6 * kPi * t);
}
double synthetic_y(double t) {
  return 0.05 * std::sin(4 * kPi * t);
}

// Static: the fit's buffers and the samples are too big for a test's stack on target.
Fit g_fit;
std::array<double, kFitSamples> g_phases;
std::array<double, kFitSamples> g_values;

// RMS of model − signal over the 1 kHz period, over the signal's peak-to-peak.
template <typename Signal>
double normalised_rms(const Model& model, Signal signal) {
  double sum = 0.0;
  double low = 1e9;
  double high = -1e9;
  for (std::size_t j = 0; j < kCheckSamples; ++j) {
    const double t = static_cast<double>(j) / kCheckSamples;
    const double value = signal(t);
    const double error = model.evaluate(t) - value;
    sum += error * error;
    low = std::fmin(low, value);
    high = std::fmax(high, value);
  }
  return std::sqrt(sum / kCheckSamples) / (high - low);
}

template <typename Signal>
wiper::Result<wiper::KernelFitReport<double>> fit_signal(Signal signal,
                                                         const wiper::KernelFitOptions& options,
                                                         Model& model,
                                                         std::size_t samples = kFitSamples) {
  for (std::size_t j = 0; j < samples; ++j) {
    g_phases[j] = static_cast<double>(j) / static_cast<double>(samples);
    g_values[j] = signal(g_phases[j]);
  }
  return g_fit.fit(std::span<const double>(g_phases).first(samples),
                   std::span<const double>(g_values).first(samples), options, model);
}

Model g_model = [] {
  const std::array<wiper::GaussKernel<double>, 1> one{{{0.0, 0.0, 20.0}}};
  return Model::create(one).value();
}();

}  // namespace

TEST_GROUP(KernelFit){};

TEST(KernelFit, FitsTheSyntheticStrokeWithTwentyFiveKernels) {
  wiper::KernelFitOptions options;
  options.kernels = 25;
  const auto x_report = fit_signal(synthetic_x, options, g_model);
  CHECK(x_report.ok());
  const double x_nrms = normalised_rms(g_model, synthetic_x);
  UNSIGNED_LONGS_EQUAL(25, g_model.size());
  const auto y_report = fit_signal(synthetic_y, options, g_model);
  CHECK(y_report.ok());
  const double y_nrms = normalised_rms(g_model, synthetic_y);
  DOUBLES_EQUAL(0.0, x_nrms, 0.005);  // nRMS ≤ 0.005 (a failure prints the value)
  DOUBLES_EQUAL(0.0, y_nrms, 0.005);
  // Optimising centres and widths too must improve on the least-squares start.
  CHECK(x_report->rms <= x_report->least_squares_rms);
  CHECK(y_report->rms <= y_report->least_squares_rms);
  CHECK(x_report->iterations > 0);
}

TEST(KernelFit, MovesCentresAndWidthsTowardsAModelItCanRepresent) {
  // Samples drawn from a 6-kernel model with uneven centres and widths.
  const std::array<wiper::GaussKernel<double>, 6> truth_kernels{{{0.05, 14.0 * 0.0, 14.0},
                                                                 {-0.02, 15.0 * 0.18, 15.0},
                                                                 {0.04, 13.0 * 0.33, 13.0},
                                                                 {0.01, 16.0 * 0.5, 16.0},
                                                                 {-0.03, 14.0 * 0.66, 14.0},
                                                                 {0.02, 15.0 * 0.84, 15.0}}};
  const Model truth = Model::create(truth_kernels).value();
  wiper::KernelFitOptions options;
  options.kernels = 6;
  options.max_iterations = 300;
  options.relative_tolerance = 0.0;
  const auto report =
      fit_signal([&](double t) { return truth.evaluate(t); }, options, g_model, 120);
  CHECK(report.ok());
  // From evenly spaced equal kernels, least squares alone misses by ~4 % of the largest
  // weight; moving centres and widths must close most of that gap.
  CHECK(report->least_squares_rms > 1e-3);
  CHECK(report->rms < report->least_squares_rms / 20.0);
}

TEST(KernelFit, LeastSquaresOnlyWhenNoIterationsAreAllowed) {
  wiper::KernelFitOptions options;
  options.kernels = 10;
  options.max_iterations = 0;
  const auto report = fit_signal(synthetic_y, options, g_model);
  CHECK(report.ok());
  UNSIGNED_LONGS_EQUAL(0, report->iterations);
  DOUBLES_EQUAL(report->least_squares_rms, report->rms, 1e-15);
}

TEST(KernelFit, RefusesBadSamplesAndLeavesTheModelAlone) {
  wiper::KernelFitOptions options;
  options.kernels = 10;
  const Model before = g_model;
  std::array<double, 40> phases{};
  std::array<double, 40> values{};
  for (std::size_t j = 0; j < phases.size(); ++j) {
    phases[j] = static_cast<double>(j) / phases.size();
    values[j] = synthetic_y(phases[j]);
  }
  CHECK_EQUAL(
      wiper::Status::empty_input,
      g_fit.fit(std::span<const double>(), std::span<const double>(), options, g_model).status());
  CHECK_EQUAL(
      wiper::Status::degenerate_input,
      g_fit.fit(std::span<const double>(phases).first(20), values, options, g_model).status());
  options.kernels = 14;  // 40 samples cannot pin 3·14 parameters
  CHECK_EQUAL(wiper::Status::degenerate_input,
              g_fit.fit(phases, values, options, g_model).status());
  options.kernels = 33;
  CHECK_EQUAL(wiper::Status::over_capacity, g_fit.fit(phases, values, options, g_model).status());
  options.kernels = 0;
  CHECK_EQUAL(wiper::Status::out_of_range, g_fit.fit(phases, values, options, g_model).status());
  options.kernels = 10;
  values[3] = std::numeric_limits<double>::infinity();
  CHECK_EQUAL(wiper::Status::non_finite_input,
              g_fit.fit(phases, values, options, g_model).status());
  values[3] = 1e200;  // finite, but its square is not: the error cannot be measured
  CHECK_EQUAL(wiper::Status::out_of_range, g_fit.fit(phases, values, options, g_model).status());
  values[3] = 0.0;
  phases[5] = 1.0;
  CHECK_EQUAL(wiper::Status::out_of_range, g_fit.fit(phases, values, options, g_model).status());
  UNSIGNED_LONGS_EQUAL(before.size(), g_model.size());
  DOUBLES_EQUAL(before.kernel(0).weight, g_model.kernel(0).weight, 0.0);
}

namespace {
wiper::KernelFit<float, 4> g_float_fit;
}  // namespace

TEST(KernelFit, TheReportedErrorIsTheReturnedModelsEvenWhenACentreRunsFarOut) {
  // 33 samples, 31 of them at phase 0 and one a subnormal: the line search throws the kernel's
  // centre 133112 spacings out, where h·c in float no longer holds the phase the fit measured
  // (kernel_fit_fuzz). The model must be the one whose error is reported.
  std::array<float, 33> phases{};
  std::array<float, 33> values{};
  phases[0] = 0.661120355f;
  values[0] = 0.739246309f;
  phases[1] = 0.747058809f;
  values[1] = 8.54652914e-39f;
  wiper::KernelFitOptions options;
  options.kernels = 1;
  options.max_iterations = 2;
  wiper::KernelModel<float, 4> model;
  const auto report = g_float_fit.fit(phases, values, options, model);
  CHECK(report.ok());
  double sum = 0.0;
  for (std::size_t j = 0; j < phases.size(); ++j) {
    const double error =
        static_cast<double>(model.evaluate_all(phases[j])) - static_cast<double>(values[j]);
    sum += error * error;
  }
  DOUBLES_EQUAL(static_cast<double>(report->rms),
                std::sqrt(sum / static_cast<double>(phases.size())), 1e-6);
}
