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
T floor(T x) {
  return std::floor(x);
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
/// Other scalars: their own exp (found by ADL).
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
/// double: x = n·ln2/32 + r with |r| <= ln2/64, e^x = 2^(n>>5)·2^((n&31)/32)·e^r with a
/// 32-entry table and a degree-5 polynomial; relative error below 4e-15 (tested). Values
/// under 2^−1022 become 0.
inline double exp_nonpositive(double x) {
  static constexpr double kTwoToThirtySeconds[32] = {1.0,
                                                     1.0218971486541166,
                                                     1.0442737824274138,
                                                     1.0671404006768237,
                                                     1.0905077326652577,
                                                     1.1143867425958924,
                                                     1.1387886347566916,
                                                     1.1637248587775775,
                                                     1.189207115002721,
                                                     1.215247359980469,
                                                     1.241857812073484,
                                                     1.2690509571917332,
                                                     1.2968395546510096,
                                                     1.3252366431597413,
                                                     1.3542555469368927,
                                                     1.383909881963832,
                                                     1.4142135623730951,
                                                     1.4451808069770467,
                                                     1.4768261459394993,
                                                     1.5091644275934228,
                                                     1.5422108254079407,
                                                     1.5759808451078865,
                                                     1.6104903319492543,
                                                     1.645755478153965,
                                                     1.681792830507429,
                                                     1.718619298122478,
                                                     1.7562521603732995,
                                                     1.7947090750031072,
                                                     1.8340080864093424,
                                                     1.8741676341103,
                                                     1.9152065613971474,
                                                     1.9571441241754002};
  if (x < -708.0) {
    return 0.0;
  }
  const int n = static_cast<int>(x * 46.16624130844683 - 0.5);  // round(x·32/ln2), x <= 0
  const double nf = static_cast<double>(n);
  const double r =
      (x - nf * 0.021660849219188094) - nf * 1.733101967801894e-10;  // ln2/32 = hi + lo
  const double p =
      1.0 + r * (1.0 + r * (0.5 + r * (1.0 / 6.0 + r * (1.0 / 24.0 + r * (1.0 / 120.0)))));
  const auto exponent = static_cast<std::uint64_t>((n >> 5) + 1023) << 52;  // floor(n/32)
  return p * kTwoToThirtySeconds[n & 31] * std::bit_cast<double>(exponent);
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

namespace detail {
/// sin and cos of r + quadrant·π/2 from those of r.
template <typename Scalar>
inline void place_in_quadrant(int quadrant, Scalar sin_r, Scalar cos_r, Scalar& sine,
                              Scalar& cosine) {
  switch (quadrant) {
    case 0:
      sine = sin_r;
      cosine = cos_r;
      break;
    case 1:
      sine = cos_r;
      cosine = -sin_r;
      break;
    case 2:
      sine = -sin_r;
      cosine = -cos_r;
      break;
    default:
      sine = -cos_r;
      cosine = sin_r;
      break;
  }
}
}  // namespace detail

/// sin and cos of `angle` (radians, |angle| < 1e6) from IEEE double arithmetic alone — no libm —
/// so host and target get the same bits: quadrant reduction by π/2 (split in two for
/// precision), then Taylor series to x¹⁷ on |r| <= π/4 (truncation below 1e-17).
inline void sin_cos(double angle, double& sine, double& cosine) {
  constexpr double kTwoOverPi = 0.63661977236758134308;
  constexpr double kHalfPiHigh = 1.5707963267341256;  // π/2 = high + low
  constexpr double kHalfPiLow = 6.077100506506192e-11;
  const double scaled = angle * kTwoOverPi;
  const long quadrant = static_cast<long>(scaled + (scaled >= 0.0 ? 0.5 : -0.5));
  const double q = static_cast<double>(quadrant);
  const double r = (angle - q * kHalfPiHigh) - q * kHalfPiLow;
  const double r2 = r * r;
  double sin_r = 1.0;
  double cos_r = 1.0;
  for (int k = 8; k >= 1; --k) {  // Horner: 1 − r²/((2k)(2k+1))·(…)
    sin_r = 1.0 - r2 / static_cast<double>((2 * k) * (2 * k + 1)) * sin_r;
    cos_r = 1.0 - r2 / static_cast<double>((2 * k - 1) * (2 * k)) * cos_r;
  }
  sin_r *= r;
  detail::place_in_quadrant(static_cast<int>(((quadrant % 4) + 4) % 4), sin_r, cos_r, sine, cosine);
}

/// The float counterpart for the control tick's kinematics (a joint's angle plus its offset,
/// |angle| <= 1000 rad): newlib's sinf and cosf cost the Cortex-M4 over a hundred instructions
/// each, seven of each a tick. Reduction by π/2 in three float parts (each product with the
/// quadrant exact below 2^10 quadrants), then Taylor polynomials to r⁹ and r¹⁰ on |r| <= π/4
/// (truncation below 3e-9). Within 2.5e-7 of the exact values (tested); no libm: the same bits
/// on host and target.
inline void sin_cos(float angle, float& sine, float& cosine) {
  constexpr float kTwoOverPi = 0.636619772f;
  constexpr float kHalfPi1 = 1.5703125f;  // π/2 = 1 + 2 + 3, the first two short in bits
  constexpr float kHalfPi2 = 4.838407039642334e-4f;
  constexpr float kHalfPi3 = -1.3909067675399456e-08f;
  const float scaled = angle * kTwoOverPi;
  const int quadrant = static_cast<int>(scaled + (scaled >= 0.0f ? 0.5f : -0.5f));
  const auto q = static_cast<float>(quadrant);
  const float r = ((angle - q * kHalfPi1) - q * kHalfPi2) - q * kHalfPi3;
  const float r2 = r * r;
  const float sin_r =
      r * (1.0f + r2 * (-1.0f / 6.0f +
                        r2 * (1.0f / 120.0f + r2 * (-1.0f / 5040.0f + r2 * (1.0f / 362880.0f)))));
  const float cos_r =
      1.0f +
      r2 * (-0.5f + r2 * (1.0f / 24.0f + r2 * (-1.0f / 720.0f + r2 * (1.0f / 40320.0f +
                                                                      r2 * (-1.0f / 3628800.0f)))));
  // Two's complement: quadrant & 3 is the quadrant mod 4, also below zero.
  detail::place_in_quadrant(quadrant & 3, sin_r, cos_r, sine, cosine);
}

}  // namespace wiper
