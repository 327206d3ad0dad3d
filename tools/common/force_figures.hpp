#pragma once

#include <cmath>

namespace wiper::tools {

/// The pressing force over a set of samples: its mean and RMS error from the set-point.
struct ForceFigures {
  void add(double force_n, double target_n) {
    sum += force_n;
    error_sq += (force_n - target_n) * (force_n - target_n);
    ++samples;
  }
  double mean() const { return samples > 0 ? sum / static_cast<double>(samples) : 0.0; }
  double rms_error() const {
    return samples > 0 ? std::sqrt(error_sq / static_cast<double>(samples)) : 0.0;
  }

  double sum = 0.0;       ///< N
  double error_sq = 0.0;  ///< N²
  long samples = 0;
};

}  // namespace wiper::tools
