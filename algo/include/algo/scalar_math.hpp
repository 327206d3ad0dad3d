#pragma once

#include <cmath>

// The few functions the 1 kHz path needs from a scalar, so that algo/ templates run unchanged on
// float, double and the fixed-point type: call them unqualified (`using wiper::math::exp;`
// is not needed); float and double resolve here, the fixed-point type by argument-dependent
// lookup in its own namespace.

namespace wiper {

inline float exp(float x) {
  return std::exp(x);
}
inline double exp(double x) {
  return std::exp(x);
}
inline float sqrt(float x) {
  return std::sqrt(x);
}
inline double sqrt(double x) {
  return std::sqrt(x);
}
inline float abs(float x) {
  return std::fabs(x);
}
inline double abs(double x) {
  return std::fabs(x);
}
inline bool is_finite(float x) {
  return std::isfinite(x);
}
inline bool is_finite(double x) {
  return std::isfinite(x);
}
inline bool is_nan(float x) {
  return std::isnan(x);
}
inline bool is_nan(double x) {
  return std::isnan(x);
}
inline bool is_positive_infinity(float x) {
  return std::isinf(x) && x > 0.0f;
}
inline bool is_positive_infinity(double x) {
  return std::isinf(x) && x > 0.0;
}

/// x^n for a small non-negative integer n, by repeated multiplication (no pow, works for any
/// scalar with operator*).
template <typename Scalar>
Scalar integer_power(Scalar x, int n) {
  Scalar result = Scalar(1);
  for (int i = 0; i < n; ++i) {
    result = result * x;
  }
  return result;
}

}  // namespace wiper
