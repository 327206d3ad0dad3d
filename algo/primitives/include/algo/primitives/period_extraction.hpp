#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// Tuning of PeriodExtractor.
struct PeriodExtractionOptions {
  double min_period_s = 0.1;        ///< shortest period searched for
  double max_grid_rate_hz = 250.0;  ///< the recording is resampled at min(its rate, this)
};

/// What PeriodExtractor found.
struct PeriodReport {
  double period_s;       ///< the mean cycle length
  std::size_t cycles;    ///< complete cycles cut out and averaged
  double variability;    ///< RMS of (cycle − mean cycle) over the mean's peak-to-peak, worse axis
  double drift_m;        ///< how far the slow drift (removed) moved from start to end
  double closure_gap_m;  ///< the mean cycle's end-to-start mismatch before it was closed
  double periodicity;    ///< normalised autocorrelation at the period, in (0, 1]; 0 for one stroke
  bool one_stroke = false;  ///< learnt from a single demonstrated period (cycles = 1)
};

/// Extracts one closed period of a rhythmic movement from a continuous demonstration of
/// several cycles (the paper's future work, §IV): people demonstrate a few circles more easily
/// than exactly one.
///
/// 1. Resample the recording on a uniform grid (linear interpolation).
/// 2. Estimate the period from the autocorrelation of the linearly detrended signal, each lag
///    normalised by the energy of its overlap (first peak after the first zero crossing,
///    refined by a parabola).
/// 3. Remove the drift (the hand moving across the table while it circles): a centred moving
///    average over exactly one period keeps the drift and cancels the rhythm.
/// 4. Cut cycles at one-period steps, each boundary re-aligned by cross-correlation against
///    the first cycle (±1/8 period), so tempo changes do not smear the average.
/// 5. Resample every cycle on CyclePoints phases (Catmull-Rom), average, close the mean cycle
///    (remove the end-to-start mismatch linearly over the phase) and report the spread.
///
/// A recording in which no period repeats may be one stroke, as the paper teaches (§II: the
/// arm guided through one period): its rests at either end trimmed (the hand slower than
/// kRestSpeedFraction of its peak speed; find_motion), it is that period if it ends within
/// kNearFraction of the extent from where it began, the gap closed as in 5. It is refused
/// as open_stroke if it does not, and as partial_cycle if, having come back past its start
/// heading as it began, it leaves the start's neighbourhood again for less than half a period
/// more (the period ends at the closest approach to the start; a hand settling there after it
/// is no second lap).
///
/// MaxGrid bounds the resampled recording; all buffers are members (no heap): with double,
/// about (8·Dofs + 16)·MaxGrid bytes, so give it static storage.
template <typename Scalar, int Dofs, std::size_t MaxGrid, std::size_t CyclePoints>
class PeriodExtractor {
  static_assert(Dofs >= 1 && CyclePoints >= 8, "at least one axis and 8 cycle points");

 public:
  static constexpr std::size_t kMinimumSamples = 16;
  static constexpr double kRestSpeedFraction = 0.05;  ///< a still hand, of its peak speed
  static constexpr double kSpeedWindowS = 0.02;       ///< the hand's speed is taken over 20 ms
  static constexpr double kNearFraction = 0.15;  ///< a stroke's end near its start, of its extent

  using Channels = std::array<std::span<const Scalar>, static_cast<std::size_t>(Dofs)>;

  /// time: seconds, strictly increasing; channels: one position series per axis (metres), each
  /// as long as `time`. Errors (and the previous result kept): too_few_samples (< 16 samples),
  /// degenerate_input (lengths differ), non_finite_input, non_increasing_time,
  /// constant_signal, over_capacity (the grid would exceed MaxGrid); when no period repeats and
  /// the recording is not one stroke: open_stroke (its end far from its start), partial_cycle
  /// (one period and less than half another), too_few_cycles (it repeats sooner, but no period
  /// stands out), too_few_samples (a stroke of under 16 grid samples or min_period_s).
  Result<PeriodReport> extract(std::span<const Scalar> time, const Channels& channels,
                               const PeriodExtractionOptions& options = {}) {
    WIPER_TRY(validate(time, channels, options));
    const double duration = static_cast<double>(time[time.size() - 1] - time[0]);
    const double input_rate = static_cast<double>(time.size() - 1) / duration;
    const double rate = std::fmin(input_rate, options.max_grid_rate_hz);
    const auto grid_size = static_cast<std::size_t>(std::floor(duration * rate)) + 1;
    if (grid_size > MaxGrid) {
      return Status::over_capacity;
    }
    resample(time, channels, rate, grid_size);
    find_motion(rate);

    // Period from the autocorrelation of the linearly detrended signal.
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      remove_linear_trend(axis);
    }
    const double min_lag = std::fmax(2.0, options.min_period_s * rate);
    const double max_lag = static_cast<double>(grid_size - 1) / 1.5;
    double periodicity = 0.0;
    double period = 0.0;
    if (min_lag < max_lag) {
      prepare_correlation();
      for (std::size_t lag = 0; lag <= static_cast<std::size_t>(max_lag) + 1; ++lag) {
        correlation_[lag] = autocorrelation(lag);
      }
      // The search starts at the first whole lag at or past the shortest period, so the
      // refined period is at most half a grid step short of it (period_extraction_fuzz).
      period = find_period(static_cast<std::size_t>(std::ceil(min_lag)),
                           static_cast<std::size_t>(max_lag), periodicity);
    }
    // No repeat over 1.5 cycles of the motion (the hand's rests do not count): one stroke?
    if (!(period > 0.0) || 1.5 * period > static_cast<double>(motion_end_ - motion_first_)) {
      return extract_one_stroke(time, channels, rate, grid_size, options);
    }

    // Drift: the one-period moving average of the raw grid; the rhythm is what is left.
    resample(time, channels, rate, grid_size);
    double drift_squared = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      const double moved = remove_moving_average(axis, period);
      drift_squared += moved * moved;
    }

    const std::size_t cycles = cut_cycles(period);
    if (cycles < 1) {
      return Status::too_few_cycles;
    }
    double closure_squared = 0.0;
    const double variability = average_cycles(cycles, closure_squared);
    return PeriodReport{
        period / rate, cycles, variability, std::sqrt(drift_squared), std::sqrt(closure_squared),
        periodicity};
  }

  /// The extracted, closed mean cycle of one axis: CyclePoints values at phases k/CyclePoints,
  /// drift removed (centred on the rhythm's mean). Valid after a successful extract().
  std::span<const Scalar> cycle(int axis) const {
    WIPER_ASSERT(axis >= 0 && axis < Dofs);
    return mean_cycle_[static_cast<std::size_t>(axis)];
  }

 private:
  static constexpr std::size_t kAxes = static_cast<std::size_t>(Dofs);
  // The shortest lag searched is 2 grid samples, so a grid holds at most MaxGrid/2 cycles.
  static constexpr std::size_t kMaxBoundaries = MaxGrid / 2 + 2;

  // The recording as one stroke (the class comment): rests trimmed, checked for an earlier
  // pass through its start and for its end near its start, then closed and centred.
  Result<PeriodReport> extract_one_stroke(std::span<const Scalar> time, const Channels& channels,
                                          double rate, std::size_t grid_size,
                                          const PeriodExtractionOptions& options) {
    resample(time, channels, rate, grid_size);  // the periodic search detrended the grid
    const double extent = extent_;
    const std::size_t first = motion_first_;
    const std::size_t end = motion_end_;
    const std::size_t length = end - first;
    if (length + 1 < kMinimumSamples || static_cast<double>(length) / rate < options.min_period_s) {
      return Status::too_few_samples;
    }
    const double near = kNearFraction * extent;
    // Where the stroke closes: its closest approach to the start once it comes back near it,
    // heading as it began, after going 0.4 of its extent away (a closed stroke goes at least
    // half). What follows is the hand settling, unless it leaves the start's neighbourhood again:
    // a second lap, begun and not finished.
    std::size_t closes = end;
    const std::size_t ahead = std::max<std::size_t>(1, length / 20);
    bool away = false;
    for (std::size_t g = first + 1; g + ahead <= end; ++g) {
      const double from_start = distance(g, first);
      if (from_start > 0.4 * extent) {
        away = true;
      } else if (away && from_start <= near && same_heading(g, first, ahead)) {
        closes = g;
        while (closes < end && distance(closes + 1, first) < distance(closes, first)) {
          ++closes;
        }
        for (std::size_t h = closes; h <= end; ++h) {
          if (distance(h, first) > near) {
            return static_cast<double>(length) <= 1.5 * static_cast<double>(closes - first)
                       ? Status::partial_cycle
                       : Status::too_few_cycles;
          }
        }
        break;
      }
    }
    const double gap = distance(closes, first);
    if (gap > near) {
      return Status::open_stroke;
    }
    const std::size_t period = closes - first;
    if (period + 1 < kMinimumSamples || static_cast<double>(period) / rate < options.min_period_s) {
      return Status::too_few_samples;
    }
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      double mean = 0.0;
      for (std::size_t g = first; g < closes; ++g) {
        mean += grid_[axis][g];
      }
      mean /= static_cast<double>(period);
      for (std::size_t g = 0; g < grid_size_; ++g) {
        grid_[axis][g] -= mean;
      }
    }
    boundaries_[0] = static_cast<double>(first);
    boundaries_[1] = static_cast<double>(closes);
    double closure_squared = 0.0;
    const double variability = average_cycles(1, closure_squared);
    PeriodReport report{static_cast<double>(period) / rate, 1,  variability, 0.0,
                        std::sqrt(closure_squared),         0.0};
    report.one_stroke = true;
    return report;
  }

  // The grid's extent and the span [motion_first_, motion_end_] between the hand's rests. The
  // motion starts where the hand, before it first goes kNearFraction of the extent from where
  // the recording began, was last slower than kRestSpeedFraction of its peak speed (so an arm
  // still settling as the recording starts, within that radius, is no part of the stroke); it
  // ends as it starts, the recording read backwards.
  void find_motion(double rate) {
    extent_ = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      const auto [low, high] =
          std::minmax_element(grid_[axis].begin(), grid_[axis].begin() + grid_size_);
      extent_ = std::fmax(extent_, *high - *low);
    }
    const std::size_t last = grid_size_ - 1;
    const auto window = static_cast<std::size_t>(std::fmax(1.0, std::round(kSpeedWindowS * rate)));
    double peak = 0.0;
    for (std::size_t g = window; g <= last; ++g) {
      peak = std::fmax(peak, distance(g, g - window));
    }
    const double rest = kRestSpeedFraction * peak;  // over `window` grid steps
    const double radius = kNearFraction * extent_;
    // The speed over the window behind the start and ahead of the end, so that neither takes
    // in rest.
    std::size_t leaves = 0;
    while (leaves < last && distance(leaves, 0) <= radius) {
      ++leaves;
    }
    motion_first_ = leaves;
    while (motion_first_ > 0 &&
           distance(motion_first_, motion_first_ - std::min(window, motion_first_)) > rest) {
      --motion_first_;
    }
    std::size_t arrives = last;
    while (arrives > motion_first_ && distance(arrives, last) <= radius) {
      --arrives;
    }
    motion_end_ = arrives;
    while (motion_end_ < last &&
           distance(std::min(motion_end_ + window, last), motion_end_) > rest) {
      ++motion_end_;
    }
  }

  double distance(std::size_t a, std::size_t b) const {
    double squared = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      const double d = grid_[axis][a] - grid_[axis][b];
      squared += d * d;
    }
    return std::sqrt(squared);
  }

  // Whether the motion over the next `ahead` samples from a and from b points the same way
  // (within 60°).
  bool same_heading(std::size_t a, std::size_t b, std::size_t ahead) const {
    double dot = 0.0;
    double norm_a = 0.0;
    double norm_b = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      const double da = grid_[axis][a + ahead] - grid_[axis][a];
      const double db = grid_[axis][b + ahead] - grid_[axis][b];
      dot += da * db;
      norm_a += da * da;
      norm_b += db * db;
    }
    return norm_a > 0.0 && norm_b > 0.0 && dot > 0.5 * std::sqrt(norm_a * norm_b);
  }

  Status validate(std::span<const Scalar> time, const Channels& channels,
                  const PeriodExtractionOptions& options) const {
    if (!(options.min_period_s > 0.0) || !(options.max_grid_rate_hz > 0.0) ||
        !std::isfinite(options.min_period_s) || !std::isfinite(options.max_grid_rate_hz)) {
      return Status::out_of_range;
    }
    if (time.size() < kMinimumSamples) {
      return Status::too_few_samples;
    }
    for (const auto& channel : channels) {
      if (channel.size() != time.size()) {
        return Status::degenerate_input;
      }
    }
    for (std::size_t j = 0; j < time.size(); ++j) {
      if (!is_finite(time[j])) {
        return Status::non_finite_input;
      }
      for (const auto& channel : channels) {
        if (!is_finite(channel[j])) {
          return Status::non_finite_input;
        }
      }
    }
    for (std::size_t j = 1; j < time.size(); ++j) {
      if (!(time[j] > time[j - 1])) {
        return Status::non_increasing_time;
      }
    }
    double spread = 0.0;
    for (const auto& channel : channels) {
      Scalar low = channel[0];
      Scalar high = channel[0];
      for (const Scalar v : channel) {
        low = v < low ? v : low;
        high = v > high ? v : high;
      }
      spread = std::fmax(spread, static_cast<double>(high - low));
    }
    if (!(spread > 1e-9)) {  // below a nanometre: nothing moved
      return Status::constant_signal;
    }
    return Status::ok;
  }

  void resample(std::span<const Scalar> time, const Channels& channels, double rate,
                std::size_t grid_size) {
    grid_size_ = grid_size;
    std::size_t source = 0;
    const double t0 = static_cast<double>(time[0]);
    for (std::size_t g = 0; g < grid_size; ++g) {
      const double t = t0 + static_cast<double>(g) / rate;
      while (source + 2 < time.size() && static_cast<double>(time[source + 1]) < t) {
        ++source;
      }
      const double ta = static_cast<double>(time[source]);
      const double tb = static_cast<double>(time[source + 1]);
      const double u = std::fmin(1.0, std::fmax(0.0, (t - ta) / (tb - ta)));
      for (std::size_t axis = 0; axis < kAxes; ++axis) {
        const double a = static_cast<double>(channels[axis][source]);
        const double b = static_cast<double>(channels[axis][source + 1]);
        grid_[axis][g] = a + u * (b - a);
      }
    }
  }

  void remove_linear_trend(std::size_t axis) {
    const double n = static_cast<double>(grid_size_);
    double sum_x = 0.0, sum_y = 0.0, sum_xx = 0.0, sum_xy = 0.0;
    for (std::size_t g = 0; g < grid_size_; ++g) {
      const double x = static_cast<double>(g);
      sum_x += x;
      sum_y += grid_[axis][g];
      sum_xx += x * x;
      sum_xy += x * grid_[axis][g];
    }
    const double slope = (n * sum_xy - sum_x * sum_y) / (n * sum_xx - sum_x * sum_x);
    const double offset = (sum_y - slope * sum_x) / n;
    for (std::size_t g = 0; g < grid_size_; ++g) {
      grid_[axis][g] -= offset + slope * static_cast<double>(g);
    }
  }

  // Autocorrelation at an integer lag, summed over the axes and normalised by the energy of
  // the two overlapping stretches (so a perfectly periodic signal scores exactly 1 at its
  // period, however short the recording). Needs energy_prefix_ from prepare_correlation().
  double autocorrelation(std::size_t lag) const {
    double sum = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      for (std::size_t g = 0; g + lag < grid_size_; ++g) {
        sum += grid_[axis][g] * grid_[axis][g + lag];
      }
    }
    const double head = energy_prefix_[grid_size_ - lag];                  // samples [0, n − lag)
    const double tail = energy_prefix_[grid_size_] - energy_prefix_[lag];  // samples [lag, n)
    return head > 0.0 && tail > 0.0 ? sum / std::sqrt(head * tail) : 0.0;
  }

  void prepare_correlation() {
    energy_prefix_[0] = 0.0;
    for (std::size_t g = 0; g < grid_size_; ++g) {
      double energy = 0.0;
      for (std::size_t axis = 0; axis < kAxes; ++axis) {
        energy += grid_[axis][g] * grid_[axis][g];
      }
      energy_prefix_[g + 1] = energy_prefix_[g] + energy;
    }
  }

  // The first strong autocorrelation peak after the first zero crossing, in grid samples
  // (fractional), or 0 if there is none. Reads correlation_[0 .. max_lag + 1].
  double find_period(std::size_t min_lag, std::size_t max_lag, double& periodicity) const {
    const double energy = correlation_[0];
    std::size_t lag = 1;
    while (lag <= max_lag && correlation_[lag] > 0.0) {
      ++lag;
    }
    if (lag > max_lag) {
      return 0.0;
    }
    const std::size_t first = std::max(lag, min_lag);
    double best = -1.0;
    for (std::size_t l = first; l <= max_lag; ++l) {
      best = std::fmax(best, correlation_[l]);
    }
    if (!(best > 0.2 * energy)) {  // energy = correlation at lag 0 = 1
      return 0.0;                  // nothing repeats
    }
    for (std::size_t l = first; l <= max_lag; ++l) {
      const double r = correlation_[l];
      const double left = correlation_[l - 1];
      const double right = correlation_[l + 1];
      if (r >= 0.8 * best && r >= left && r >= right) {
        const double curvature = left - 2.0 * r + right;
        const double shift = curvature < 0.0 ? 0.5 * (left - right) / curvature : 0.0;
        periodicity = r / energy;
        return static_cast<double>(l) + std::fmax(-0.5, std::fmin(0.5, shift));
      }
    }
    return 0.0;
  }

  // Subtracts the centred moving average over one period (clamped at the ends); returns how
  // far that average moved from the first to the last sample.
  double remove_moving_average(std::size_t axis, double period) {
    std::array<double, MaxGrid + 2>& drift = correlation_;  // no longer needed: reuse it
    const auto window = static_cast<std::size_t>(std::lround(period));
    const std::size_t half = window / 2;
    for (std::size_t g = 0; g < grid_size_; ++g) {
      std::size_t first = g > half ? g - half : 0;
      if (first + window > grid_size_) {
        first = grid_size_ - window;
      }
      double sum = 0.0;
      for (std::size_t i = first; i < first + window; ++i) {
        sum += grid_[axis][i];
      }
      drift[g] = sum / static_cast<double>(window);
    }
    for (std::size_t g = 0; g < grid_size_; ++g) {
      grid_[axis][g] -= drift[g];
    }
    return drift[grid_size_ - 1] - drift[0];
  }

  double value_at(std::size_t axis, double position) const {
    // Catmull-Rom through the four neighbouring grid samples (ends clamped).
    const double floor_position = std::floor(position);
    const auto i = static_cast<long>(floor_position);
    const double u = position - floor_position;
    auto sample = [&](long k) {
      const long last = static_cast<long>(grid_size_) - 1;
      return grid_[axis][static_cast<std::size_t>(k < 0 ? 0 : (k > last ? last : k))];
    };
    const double p0 = sample(i - 1), p1 = sample(i), p2 = sample(i + 1), p3 = sample(i + 2);
    return p1 + 0.5 * u *
                    (p2 - p0 +
                     u * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + u * (3.0 * (p1 - p2) + p3 - p0)));
  }

  // Cross-correlation of one period starting at `start` with the first cycle.
  double match(double start, double period) const {
    const auto length = static_cast<std::size_t>(period);
    double sum = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      for (std::size_t i = 0; i < length; ++i) {
        sum += grid_[axis][i] * value_at(axis, start + static_cast<double>(i));
      }
    }
    return sum;
  }

  std::size_t cut_cycles(double period) {
    const double last = static_cast<double>(grid_size_ - 1);
    const double search = period / 8.0;
    boundaries_[0] = 0.0;
    std::size_t count = 0;
    while (count + 1 < kMaxBoundaries) {
      const double nominal = boundaries_[count] + period;
      if (nominal > last + 1e-9) {
        break;
      }
      double best_start = nominal;
      if (nominal + search + period <= last) {  // room to re-align against the first cycle
        double best = match(nominal, period);
        const auto steps = static_cast<int>(search);
        for (int s = -steps; s <= steps; ++s) {
          const double candidate = nominal + s;
          const double score = match(candidate, period);
          if (score > best) {
            best = score;
            best_start = candidate;
          }
        }
      }
      boundaries_[++count] = best_start;
    }
    return count;
  }

  double average_cycles(std::size_t cycles, double& closure_squared) {
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      double end_value = 0.0;
      for (std::size_t j = 0; j < CyclePoints; ++j) {
        mean_[j] = 0.0;
      }
      for (std::size_t k = 0; k < cycles; ++k) {
        const double start = boundaries_[k];
        const double length = boundaries_[k + 1] - start;
        for (std::size_t j = 0; j < CyclePoints; ++j) {
          mean_[j] += value_at(axis, start + length * static_cast<double>(j) / CyclePoints);
        }
        end_value += value_at(axis, boundaries_[k + 1]);
      }
      for (std::size_t j = 0; j < CyclePoints; ++j) {
        mean_[j] /= static_cast<double>(cycles);
      }
      end_value /= static_cast<double>(cycles);
      // Close the cycle: the mean's value at phase 1 must be its value at phase 0.
      const double gap = end_value - mean_[0];
      closure_squared += gap * gap;
      for (std::size_t j = 0; j < CyclePoints; ++j) {
        mean_[j] -= gap * static_cast<double>(j) / CyclePoints;
      }
      double low = mean_[0], high = mean_[0];
      for (std::size_t j = 0; j < CyclePoints; ++j) {
        low = std::fmin(low, mean_[j]);
        high = std::fmax(high, mean_[j]);
        mean_cycle_[axis][j] = static_cast<Scalar>(mean_[j]);
      }
      // Spread of the cycles about the (unclosed) mean.
      double spread = 0.0;
      for (std::size_t k = 0; k < cycles; ++k) {
        const double start = boundaries_[k];
        const double length = boundaries_[k + 1] - start;
        for (std::size_t j = 0; j < CyclePoints; ++j) {
          const double closed_mean = mean_[j] + gap * static_cast<double>(j) / CyclePoints;
          const double d =
              value_at(axis, start + length * static_cast<double>(j) / CyclePoints) - closed_mean;
          spread += d * d;
        }
      }
      const double rms = std::sqrt(spread / static_cast<double>(cycles * CyclePoints));
      axis_variability_[axis] = high > low ? rms / (high - low) : 0.0;
    }
    double worst = 0.0;
    for (std::size_t axis = 0; axis < kAxes; ++axis) {
      worst = std::fmax(worst, axis_variability_[axis]);
    }
    return worst;
  }

  std::array<std::array<double, MaxGrid>, kAxes> grid_{};
  std::array<std::array<Scalar, CyclePoints>, kAxes> mean_cycle_{};
  std::array<double, CyclePoints> mean_{};
  std::array<double, kAxes> axis_variability_{};
  std::array<double, kMaxBoundaries> boundaries_{};
  std::array<double, MaxGrid + 2> correlation_{};
  std::array<double, MaxGrid + 1> energy_prefix_{};
  std::size_t grid_size_ = 0;
  double extent_ = 0.0;
  std::size_t motion_first_ = 0;
  std::size_t motion_end_ = 0;
};

}  // namespace wiper
