#pragma once

#include <bit>
#include <cmath>
#include <concepts>
#include <cstdint>

// The few functions the 1 kHz path needs from a scalar, so that algo/ templates run unchanged on
// float, double and the fixed-point type: call them unqualified (`using wiper::math::exp;`
// is not needed); float and double resolve here, the fixed-point type by argument-dependent
// lookup in its own namespace.

namespace wiper {

template <std::floating_point T>
T exp(T x) {
  return std::exp(x);
}
template <std::floating_point T>
T sqrt(T x) {
  return std::sqrt(x);
}
template <std::floating_point T>
T abs(T x) {
  return std::fabs(x);
}
template <std::floating_point T>
bool is_finite(T x) {
  return std::isfinite(x);
}
template <std::floating_point T>
bool is_nan(T x) {
  return std::isnan(x);
}
template <std::floating_point T>
bool is_positive_infinity(T x) {
  return std::isinf(x) && x > T(0);
}

/// e^x for x <= 0, as the kernels need it (their argument is −½a², a² < 36). float: x = n·ln2/8
/// + r with |r| <= ln2/16 (Cody-Waite, ln2/8 split in two), e^x = 2^(n>>3)·2^((n&7)/8)·e^r with
/// an 8-entry table and a cubic for e^r; relative error below 3e-7 (two float ulps), a third of
/// the instructions of newlib's expf on Cortex-M4. Values under 2^−126 become 0.
/// double: std::exp. Other scalars: their own exp (found by ADL).
inline float exp_nonpositive(float x) {
  static constexpr float kTwoToEighths[8] = {1.0f,        1.09050773f, 1.18920712f, 1.29683955f,
                                             1.41421356f, 1.54221083f, 1.68179283f, 1.83400809f};
  if (x < -87.0f) {
    return 0.0f;
  }
  const int n = static_cast<int>(x * 11.5415602f - 0.5f);  // round(x·8/ln2) for x <= 0
  const float nf = static_cast<float>(n);
  const float r = (x - nf * 0.086639404296875f) - nf * 3.99327312e-6f;  // ln2/8 = hi + lo
  const float p = 1.0f + r * (1.0f + r * (0.5f + r * 0.166666672f));
  const auto exponent = static_cast<std::uint32_t>((n >> 3) + 127) << 23;  // floor(n/8)
  return p * kTwoToEighths[n & 7] * std::bit_cast<float>(exponent);
}
inline double exp_nonpositive(double x) {
  return std::exp(x);
}
template <typename Scalar>
requires(!std::floating_point<Scalar>) Scalar exp_nonpositive(Scalar x) {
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
