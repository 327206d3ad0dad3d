#include "algo/primitives/period_extraction.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxSamples = 1100;
using Extractor = wiper::PeriodExtractor<double, 2, 1024, 128>;

// Static: the extractor's grid and the recordings are too big for a test's stack on target.
Extractor g_extractor;
std::array<double, kMaxSamples> g_t;
std::array<double, kMaxSamples> g_x;
std::array<double, kMaxSamples> g_y;

struct Recording {
  std::size_t samples;
  double rate_hz;
  double period_s;
  double radius_m;
  double drift_x_m_per_s = 0.0;
  double drift_curve_m_per_s2 = 0.0;
  double noise_m = 0.0;
  double start_phase = 0.3;
};

// A circle of the given period, drifting; the rhythm alone is r·(cos, sin)(2π(t/T + φ₀)).
void record(const Recording& r) {
  wiper::test::Xorshift32 noise{12345u};
  for (std::size_t j = 0; j < r.samples; ++j) {
    const double t = static_cast<double>(j) / r.rate_hz;
    const double angle = 2 * kPi * (t / r.period_s + r.start_phase);
    g_t[j] = t;
    g_x[j] = r.radius_m * std::cos(angle) + r.drift_x_m_per_s * t + r.drift_curve_m_per_s2 * t * t +
             r.noise_m * noise.signed_unit();
    g_y[j] = r.radius_m * std::sin(angle) + 0.5 * r.drift_x_m_per_s * t +
             r.noise_m * noise.signed_unit();
  }
}

wiper::Result<wiper::PeriodReport> extract(std::size_t samples) {
  const std::span<const double> t(g_t.data(), samples);
  return g_extractor.extract(t, {std::span<const double>(g_x.data(), samples),
                                 std::span<const double>(g_y.data(), samples)});
}

// Largest distance between the extracted cycle and the true circle, over the cycle.
double worst_distance_to_circle(double radius, double start_phase) {
  const std::span<const double> x = g_extractor.cycle(0);
  const std::span<const double> y = g_extractor.cycle(1);
  // The cycle starts where the first cut starts: at start_phase (t = 0).
  double worst = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double angle =
        2 * kPi * (static_cast<double>(j) / static_cast<double>(x.size()) + start_phase);
    worst = std::fmax(worst,
                      std::hypot(x[j] - radius * std::cos(angle), y[j] - radius * std::sin(angle)));
  }
  return worst;
}

}  // namespace

TEST_GROUP(PeriodExtraction){};

TEST(PeriodExtraction, FindsThePeriodAndShapeOfACleanCircle) {
  record({1000, 250.0, 0.8, 0.05});
  const auto report = extract(1000);
  CHECK(report.ok());
  DOUBLES_EQUAL(0.8, report->period_s, 0.8 * 1e-3);
  LONGS_EQUAL(4, static_cast<long>(report->cycles));  // 4 s of 0.8 s cycles: 4 complete ones fit
  DOUBLES_EQUAL(0.0, report->variability, 1e-3);
  DOUBLES_EQUAL(0.0, worst_distance_to_circle(0.05, 0.3), 0.0005);
}

TEST(PeriodExtraction, RemovesADriftingHand) {
  // The hand moves 3 cm/s across the table (and curves) while circling: 4 cm radius, 0.45 s.
  Recording r{600, 60.0, 0.45, 0.04};
  r.drift_x_m_per_s = 0.03;
  r.drift_curve_m_per_s2 = 0.002;
  record(r);
  const auto report = extract(600);
  CHECK(report.ok());
  DOUBLES_EQUAL(0.45, report->period_s, 0.45 * 0.01);
  CHECK(report->cycles >= 20);
  CHECK(report->drift_m > 0.2);  // 10 s at 3 cm/s and more along x
  DOUBLES_EQUAL(0.0, worst_distance_to_circle(0.04, 0.3), 0.002);
}

TEST(PeriodExtraction, ReportsTheCycleToCycleSpreadOfANoisyDemonstration) {
  Recording r{800, 100.0, 1.25, 0.05};
  r.noise_m = 0.002;  // ±2 mm uniform: RMS 1.15 mm, 1.2 % of the 10 cm peak-to-peak
  record(r);
  const auto report = extract(800);
  CHECK(report.ok());
  DOUBLES_EQUAL(1.25, report->period_s, 1.25 * 0.01);
  CHECK(report->variability > 0.005);
  CHECK(report->variability < 0.02);
  DOUBLES_EQUAL(0.0, worst_distance_to_circle(0.05, 0.3), 0.003);
}

TEST(PeriodExtraction, NeverReportsAPeriodBelowTheShortestSearched) {
  // A 1 s circle at 50 Hz (the board's grid) with 1.015 s the shortest period allowed: the
  // lag of 1 s (50 samples) lies below it, so the answer is the next repetition, 2 s, never a
  // refinement of the lag it was told to skip (period_extraction_fuzz found 1.5 steps short).
  record({400, 50.0, 1.0, 0.05});
  wiper::PeriodExtractionOptions options;
  options.min_period_s = 1.015;
  const std::span<const double> t(g_t.data(), 400);
  const auto report = g_extractor.extract(
      t, {std::span<const double>(g_x.data(), 400), std::span<const double>(g_y.data(), 400)},
      options);
  CHECK(report.ok());
  CHECK(report->period_s >= options.min_period_s - 0.5 / 50.0);
  DOUBLES_EQUAL(2.0, report->period_s, 0.02);
}

TEST(PeriodExtraction, RefusesLessThanOneAndAHalfCycles) {
  record({300, 250.0, 1.0, 0.05});  // 1.2 s of a 1 s rhythm
  CHECK_EQUAL(wiper::Status::too_few_cycles, extract(300).status());
}

TEST(PeriodExtraction, RefusesEveryKindOfBadRecording) {
  record({500, 250.0, 0.5, 0.05});
  CHECK_EQUAL(wiper::Status::too_few_samples, extract(10).status());
  g_x[17] = std::numeric_limits<double>::quiet_NaN();
  CHECK_EQUAL(wiper::Status::non_finite_input, extract(500).status());
  record({500, 250.0, 0.5, 0.05});
  g_t[40] = g_t[39];
  CHECK_EQUAL(wiper::Status::non_increasing_time, extract(500).status());
  record({500, 250.0, 0.5, 0.05});
  for (std::size_t j = 0; j < 500; ++j) {
    g_x[j] = 0.1;
    g_y[j] = -0.2;
  }
  CHECK_EQUAL(wiper::Status::constant_signal, extract(500).status());
  // The grid keeps the recording's own rate (up to 250 Hz): 1100 samples need 1100 > 1024.
  record({1100, 250.0, 0.5, 0.05});
  CHECK_EQUAL(wiper::Status::over_capacity, extract(1100).status());
  const std::span<const double> t(g_t.data(), 500);
  CHECK_EQUAL(wiper::Status::degenerate_input,
              g_extractor
                  .extract(t, {std::span<const double>(g_x.data(), 500),
                               std::span<const double>(g_y.data(), 499)})
                  .status());
}
