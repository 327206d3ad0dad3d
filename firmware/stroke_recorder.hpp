#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <span>

#include "algo/core/scalar_math.hpp"
#include "algo/core/status.hpp"

namespace wiper::firmware {

/// TEACH's recording of the tool point in the table plane. It is sampled every control tick
/// (1 kHz), averaged over `Decimation` ticks — a box filter, so the stored rate does not alias
/// the hand's tremor — and kept in a ring buffer of the newest `Capacity` averages: a long
/// demonstration keeps its last Capacity · Decimation ms. finish() turns the ring into
/// time-ordered arrays for LEARN.
template <std::size_t Capacity, std::size_t Decimation>
class StrokeRecorder {
 public:
  static constexpr float kTickS = 0.001f;
  static constexpr float kSamplePeriodS = kTickS * static_cast<float>(Decimation);

  void clear() {
    count_ = 0;
    next_ = 0;
    pending_ = 0;
    sum_x_ = 0.0f;
    sum_y_ = 0.0f;
    finished_ = false;
  }

  /// One tick's measurement: non_finite_input (and nothing kept) for NaN/Inf; invalid_state
  /// after finish() until clear().
  Status add(float x, float y) {
    if (finished_) {
      return Status::invalid_state;
    }
    if (!is_finite(x) || !is_finite(y)) {
      return Status::non_finite_input;
    }
    sum_x_ += x;
    sum_y_ += y;
    if (++pending_ < Decimation) {
      return Status::ok;
    }
    x_[next_] = sum_x_ / static_cast<float>(Decimation);
    y_[next_] = sum_y_ / static_cast<float>(Decimation);
    next_ = (next_ + 1) % Capacity;
    count_ = std::min(count_ + 1, Capacity);
    pending_ = 0;
    sum_x_ = 0.0f;
    sum_y_ = 0.0f;
    return Status::ok;
  }

  /// Ends the recording: the samples oldest first from index 0, time stamps from 0 s. A
  /// partial average at the end is dropped.
  void finish() {
    if (finished_) {
      return;
    }
    if (count_ == Capacity) {
      std::rotate(x_.begin(), x_.begin() + static_cast<std::ptrdiff_t>(next_), x_.end());
      std::rotate(y_.begin(), y_.begin() + static_cast<std::ptrdiff_t>(next_), y_.end());
    }
    for (std::size_t i = 0; i < count_; ++i) {
      t_[i] = static_cast<float>(i) * kSamplePeriodS;
    }
    finished_ = true;
  }

  std::size_t size() const { return count_; }
  bool finished() const { return finished_; }
  /// After finish(): the recording, time-ordered.
  std::span<const float> t() const { return {t_.data(), finished_ ? count_ : 0}; }
  std::span<const float> x() const { return {x_.data(), finished_ ? count_ : 0}; }
  std::span<const float> y() const { return {y_.data(), finished_ ? count_ : 0}; }

 private:
  std::array<float, Capacity> t_{};
  std::array<float, Capacity> x_{};
  std::array<float, Capacity> y_{};
  std::size_t count_ = 0;
  std::size_t next_ = 0;
  std::size_t pending_ = 0;
  float sum_x_ = 0.0f;
  float sum_y_ = 0.0f;
  bool finished_ = false;
};

}  // namespace wiper::firmware
