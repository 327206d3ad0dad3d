#pragma once

#include <bit>
#include <cmath>
#include <cstdint>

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

/// e^x for x <= 0, as the kernels need it (their argument is −½a², a² < 36). float: Cody-Waite
/// range reduction to r ∈ [−ln2/2, ln2/2] and a degree-6 polynomial, relative error below
/// 3e-7 (two float ulps), about a third of newlib's expf on Cortex-M4; values under 2^−126
/// become 0. double: std::exp. Other scalars: their own exp (found by ADL).
inline float exp_nonpositive(float x) {
  if (x < -87.0f) {
    return 0.0f;
  }
  const float k = static_cast<float>(static_cast<int>(x * 1.44269504f - 0.5f));  // round(x/ln2)
  const float r = (x - k * 0.693145752f) - k * 1.42860677e-6f;  // ln2 split in two parts
  const float p =
      1.0f +
      r * (1.0f + r * (0.5f + r * (0.166666672f + r * (0.0416666679f + r * (0.00833333377f +
                                                                            r * 0.00138888892f)))));
  const auto exponent = static_cast<std::uint32_t>(static_cast<int>(k) + 127) << 23;
  return p * std::bit_cast<float>(exponent);
}
inline double exp_nonpositive(double x) {
  return std::exp(x);
}
template <typename Scalar>
Scalar exp_nonpositive(Scalar x) {
  return exp(x);
}

/// x^n for a non-negative integer n by repeated squaring (x^8: three multiplications; no pow,
/// works for any scalar with operator*).
template <typename Scalar>
Scalar integer_power(Scalar x, int n) {
  Scalar result = Scalar(1);
  while (n > 0) {
    if ((n & 1) != 0) {
      result = result * x;
    }
    n >>= 1;
    if (n > 0) {
      x = x * x;
    }
  }
  return result;
}

}  // namespace wiper
