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

TEST(PeriodExtraction, RefusesBetweenOneAndOneAndAHalfCycles) {
  record({300, 250.0, 1.0, 0.05});  // 1.2 s of a 1 s rhythm: past its start, not yet 1.5
  CHECK_EQUAL(wiper::Status::partial_cycle, extract(300).status());
}

namespace {

// One stroke as a hand guides it (§II): still at the start for `rest_s`, `turns` of a circle
// of radius r and period T whose end is pulled `end_offset_m` off its start along x (a
// linear ramp over the stroke), then still again for `rest_s`; `settle_m`: the first rest
// begins that far off along x and decays to it (50 ms), an arm still settling as the
// recording starts. 250 Hz. Returns the samples.
std::size_t record_stroke(double turns, double end_offset_m, double rest_s = 0.4,
                          double settle_m = 0.0) {
  constexpr double kRate = 250.0;
  constexpr double kRadius = 0.08;
  constexpr double kPeriod = 1.6;
  const double moving_s = turns * kPeriod;
  const auto samples = static_cast<std::size_t>((2.0 * rest_s + moving_s) * kRate);
  for (std::size_t j = 0; j < samples; ++j) {
    const double t = static_cast<double>(j) / kRate;
    const double s = std::fmin(std::fmax(t - rest_s, 0.0), moving_s);  // time into the stroke
    const double angle = 2.0 * kPi * s / kPeriod;
    g_t[j] = t;
    g_x[j] = 0.3 + kRadius * std::cos(angle) + end_offset_m * s / moving_s +
             (t < rest_s ? settle_m * std::exp(-t / 0.05) : 0.0);
    g_y[j] = -0.1 + kRadius * std::sin(angle);
  }
  return samples;
}

}  // namespace

TEST(PeriodExtraction, OneStrokeWhoseEndReturnsNearItsStartIsThatPeriod) {
  // 1 cm off on a 16 cm stroke (6 % of its extent): the rests trimmed, the period is the
  // stroke's 1.6 s within 1 % (the trim takes the 1.6 mm either end the hand moved within its
  // rest's tolerance), the gap closed (the ramp taken out again), the cycle centred on its
  // mean (the circle's centre less half the ramp) and on the circle.
  const std::size_t n = record_stroke(1.0, 0.01);
  const auto report = extract(n);
  CHECK_EQUAL(wiper::Status::ok, report.status());
  CHECK(report->one_stroke);
  CHECK_EQUAL(1U, report->cycles);
  DOUBLES_EQUAL(1.6, report->period_s, 0.016);
  DOUBLES_EQUAL(0.01, report->closure_gap_m, 0.001);
  DOUBLES_EQUAL(0.0, report->periodicity, 0.0);
  const std::span<const double> x = g_extractor.cycle(0);
  const std::span<const double> y = g_extractor.cycle(1);
  double worst = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    worst = std::fmax(worst, std::fabs(std::hypot(x[j] + 0.005, y[j]) - 0.08));
  }
  CHECK(worst < 0.0025);  // 1.9 mm: the trimmed arc either end is closed over the cycle too
  // Closed: the circle starts at angle 0, so the phases either side of the start mirror each
  // other (the 1 cm gap left open would put them 1 cm apart).
  DOUBLES_EQUAL(x[1], x[x.size() - 1], 0.0005);
}

TEST(PeriodExtraction, AnArmSettlingAsTheRecordingStartsIsNoPartOfTheStroke) {
  // 5 mm decaying at the start (3 % of the extent, at a third of the stroke's speed): were its
  // first sample the stroke's start, the stroke would close at its closest approach to it,
  // 5 mm off, and the period would take in the 0.4 s rest.
  const auto report = extract(record_stroke(1.0, 0.0, 0.4, 0.005));
  CHECK_EQUAL(wiper::Status::ok, report.status());
  CHECK(report->one_stroke);
  DOUBLES_EQUAL(1.6, report->period_s, 0.016);
  CHECK(report->closure_gap_m < 0.001);
}

TEST(PeriodExtraction, AFigureEightStartedAtItsCrossingIsOneStroke) {
  // It passes its start half-way, heading the other way: not a second period.
  constexpr std::size_t n = 700;
  for (std::size_t j = 0; j < n; ++j) {
    const double t = static_cast<double>(j) / 250.0;
    const double angle = 2.0 * kPi * t / (static_cast<double>(n - 1) / 250.0);
    g_t[j] = t;
    g_x[j] = 0.1 * std::sin(angle);
    g_y[j] = 0.05 * std::sin(2.0 * angle);
  }
  const auto report = extract(n);
  CHECK_EQUAL(wiper::Status::ok, report.status());
  CHECK(report->one_stroke);
  DOUBLES_EQUAL(static_cast<double>(n - 1) / 250.0, report->period_s, 0.028);  // 1 %
}

TEST(PeriodExtraction, AStrokeThatDoesNotCloseOrGoesPastItsStartIsRefused) {
  CHECK_EQUAL(wiper::Status::open_stroke, extract(record_stroke(0.6, 0.0)).status());
  CHECK_EQUAL(wiper::Status::open_stroke, extract(record_stroke(1.0, 0.04)).status());  // 25 %
  CHECK_EQUAL(wiper::Status::partial_cycle, extract(record_stroke(1.3, 0.0)).status());
  // A twitch: under 16 grid samples of motion.
  CHECK_EQUAL(wiper::Status::too_few_samples, extract(record_stroke(0.02, 0.0, 0.5)).status());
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
