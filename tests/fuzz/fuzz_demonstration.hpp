#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "fuzz_input.hpp"

namespace wiper::fuzz {

/// A demonstration as the recorder would hand it over (t, x, y), up to the spans' length: either
/// raw floats (a time step, x, y per sample: anything at all), or, to reach the deep paths, a
/// periodic stroke of two harmonics per axis (period 0.3–3 s over 1.5–6 s at 20–60 Hz,
/// amplitudes to 0.3 m) with every sample nudged by the bytes that follow. One byte chooses.
struct Demonstration {
  std::size_t samples = 0;
  bool synthetic = false;
  // The synthetic stroke's make (zero for raw input): x = ax cos w + bx cos 2w, y likewise.
  float period_s = 0.0f, duration_s = 0.0f, ax = 0.0f, ay = 0.0f, bx = 0.0f, by = 0.0f;
  float noise_m = 0.0f;  ///< the nudges' peak-to-peak
};

inline Demonstration read_demonstration(FuzzInput& in, std::span<float> t, std::span<float> x,
                                        std::span<float> y) {
  const std::size_t capacity = std::min({t.size(), x.size(), y.size()});
  Demonstration made;
  if ((in.byte() & 1) != 0) {
    float time = 0.0f;
    for (; made.samples < capacity && in.left() >= 12; ++made.samples) {
      time += in.raw_float();
      t[made.samples] = time;
      x[made.samples] = in.raw_float();
      y[made.samples] = in.raw_float();
    }
    return made;
  }
  made.synthetic = true;
  made.period_s = 0.3f + 2.7f * in.unit();
  made.duration_s = 1.5f + 4.5f * in.unit();
  const float rate = 20.0f + 40.0f * in.unit();
  made.ax = 0.3f * in.unit();
  made.ay = 0.3f * in.unit();
  made.bx = 0.1f * in.unit();
  made.by = 0.1f * in.unit();
  const float lag = 6.2831853f * in.unit();
  made.noise_m = 0.02f * in.unit();
  made.samples = std::min(capacity, static_cast<std::size_t>(made.duration_s * rate));
  for (std::size_t k = 0; k < made.samples; ++k) {
    const float s = static_cast<float>(k) / rate;
    const float w = 6.2831853f * s / made.period_s;
    const float jitter = made.noise_m * (in.unit() - 0.5f);
    t[k] = s;
    x[k] = made.ax * std::cos(w) + made.bx * std::cos(2.0f * w) + jitter;
    y[k] = made.ay * std::sin(w + lag) + made.by * std::sin(2.0f * w) - jitter;
  }
  return made;
}

}  // namespace wiper::fuzz
