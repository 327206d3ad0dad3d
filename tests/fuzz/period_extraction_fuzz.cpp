// The period extraction (LEARN's first stage, the board's extractor) on arbitrary recordings:
// a typed error with the previous cycle kept, or a report inside what the recording allows (a
// period between the shortest searched and two thirds of the recording, no more cycles than
// fit, a periodicity in (0, 1]) and a mean cycle bounded by the recording's own range. A clean
// synthetic stroke (fundamental dominant, three periods or more) must be found, its period
// within 5 %.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algo/primitives/period_extraction.hpp"
#include "fuzz_check.hpp"
#include "fuzz_demonstration.hpp"
#include "stroke_learner.hpp"

namespace firmware = wiper::firmware;

namespace {

constexpr std::size_t kMaxSamples = 1200;  // the recorder's 12 s at 100 Hz
using Extractor = wiper::PeriodExtractor<float, 2, firmware::StrokeLearner::kMaxGrid,
                                         firmware::StrokeLearner::kCyclePoints>;

double range_of(std::span<const float> values) {
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return static_cast<double>(*high) - static_cast<double>(*low);
}

bool clean_stroke(const wiper::fuzz::Demonstration& d) {
  return d.synthetic && d.period_s >= 0.5f && d.duration_s >= 3.0f * d.period_s &&
         d.noise_m <= 0.002f && d.ax >= 0.05f && d.ay >= 0.05f && d.bx <= 0.25f * d.ax &&
         d.by <= 0.25f * d.ay;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) {
    return 0;
  }
  wiper::fuzz::FuzzInput in{data, size};
  wiper::PeriodExtractionOptions options;
  options.max_grid_rate_hz = firmware::StrokeLearner::kGridRateHz;
  const bool board_options = (in.byte() & 1) == 0;
  if (!board_options) {  // options from the input too: their validation
    options.min_period_s = static_cast<double>(in.raw_float());
    options.max_grid_rate_hz = static_cast<double>(in.raw_float());
  }
  static std::array<float, kMaxSamples> t{};
  static std::array<float, kMaxSamples> x{};
  static std::array<float, kMaxSamples> y{};
  const wiper::fuzz::Demonstration made = wiper::fuzz::read_demonstration(in, t, x, y);
  const std::size_t n = made.samples;
  const std::span<const float> time = std::span(t).first(n);
  const std::span<const float> xs = std::span(x).first(n);
  const std::span<const float> ys = std::span(y).first(n);

  static Extractor extractor;
  static std::array<std::array<float, firmware::StrokeLearner::kCyclePoints>, 2> before{};
  for (int axis = 0; axis < 2; ++axis) {
    const auto cycle = extractor.cycle(axis);
    std::copy(cycle.begin(), cycle.end(), before[static_cast<std::size_t>(axis)].begin());
  }
  const auto report = extractor.extract(time, {xs, ys}, options);
  if (!report.ok()) {
    FUZZ_CHECK(wiper::to_string(report.status()) != nullptr);
    for (int axis = 0; axis < 2; ++axis) {
      const auto cycle = extractor.cycle(axis);
      FUZZ_CHECK(
          std::equal(cycle.begin(), cycle.end(), before[static_cast<std::size_t>(axis)].begin()));
    }
    FUZZ_CHECK(!(board_options && clean_stroke(made)));
    return 0;
  }
  // The contract's grid: the recording resampled at min(its own rate, the option's).
  const double duration = static_cast<double>(time[n - 1]) - static_cast<double>(time[0]);
  const double rate = std::fmin(static_cast<double>(n - 1) / duration, options.max_grid_rate_hz);
  const double step = 1.0 / rate;
  const wiper::PeriodReport& r = *report;
  const std::array<double, 2> ranges{range_of(xs), range_of(ys)};
  FUZZ_CHECK(std::isfinite(r.variability) && r.variability >= 0.0);
  FUZZ_CHECK(std::isfinite(r.drift_m) && r.drift_m >= 0.0);
  FUZZ_CHECK(std::isfinite(r.closure_gap_m) && r.closure_gap_m >= 0.0);
  if (r.one_stroke) {
    // One period: the recording's moving part, which ends near where it began.
    FUZZ_CHECK(r.cycles == 1 && r.periodicity == 0.0 && r.drift_m == 0.0);
    FUZZ_CHECK(std::isfinite(r.period_s) && r.period_s >= options.min_period_s - 0.5 * step &&
               r.period_s <= duration + step);
    FUZZ_CHECK(r.closure_gap_m <=
               Extractor::kNearFraction * std::fmax(ranges[0], ranges[1]) * (1.0 + 1e-9));
  } else {
    FUZZ_CHECK(std::isfinite(r.period_s) && r.period_s >= options.min_period_s - 0.5 * step &&
               r.period_s >= 1.5 * step && 1.5 * r.period_s <= duration + step);
    // Cycles are cut at one-period steps, each re-aligned by at most an eighth of a period.
    FUZZ_CHECK(r.cycles >= 1 &&
               static_cast<double>(r.cycles) * 0.875 * r.period_s <= duration + step);
    FUZZ_CHECK(r.periodicity > 0.0 && r.periodicity <= 1.0 + 1e-6);
  }
  for (int axis = 0; axis < 2; ++axis) {
    // Drift removed, the rhythm stays within the recording's span (Catmull-Rom overshoots
    // by at most an eighth of it).
    const double bound = 2.0 * ranges[static_cast<std::size_t>(axis)] + 1e-6;
    for (const float value : extractor.cycle(axis)) {
      FUZZ_CHECK(std::isfinite(value) && std::fabs(static_cast<double>(value)) <= bound);
    }
  }
  if (board_options && clean_stroke(made)) {
    FUZZ_CHECK(std::fabs(r.period_s - static_cast<double>(made.period_s)) <=
               0.05 * static_cast<double>(made.period_s));
  }
  return 0;
}
