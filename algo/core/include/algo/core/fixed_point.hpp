#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

// A fixed-point scalar for the Cortex-M3 build (no FPU): oscillator, kernels, filter and
// generator run on it unchanged, as on float and double.

namespace wiper {

/// Q(31−F).F in an int32: value = raw / 2^F.
///
/// Scaling and overflow behaviour (stated per operation, as CMSIS-DSP does):
/// - +, −, unary −: saturate at the int32 range (never wrap).
/// - ×: the exact 64-bit product, rounded to nearest, then saturated.
/// - ÷: (a·2^F)/b in 64 bits, truncated toward zero, then saturated; ÷ 0 saturates to ±max
///   (0/0 gives 0). Slow on Cortex-M3 (a library call): the 1 kHz path divides once per step.
/// - conversion from double: rounded to nearest, saturated; NaN becomes 0.
/// - exp: 2^(x·log₂e) split into an integer shift and a degree-9 polynomial for 2^f, f ∈ [0, 1);
///   absolute error below 2e-7 for x ≤ 0, saturated above ln(2^(31−F)).
/// - sqrt: exact integer square root of raw·2^F (rounded down); negative input gives 0.
/// With F = 24 (the default, Q7.24): range ±128, resolution 6.0e-8 — positions to 60 nm,
/// kernel widths up to 128, a phase step of 1e-3 to 3e-5 relative.
template <int FractionBits = 24>
class Fixed {
  static_assert(FractionBits > 0 && FractionBits < 31, "Q(31-F).F needs 0 < F < 31");

 public:
  static constexpr int kFractionBits = FractionBits;
  static constexpr std::int64_t kOne = std::int64_t{1} << FractionBits;

  constexpr Fixed() = default;
  constexpr explicit Fixed(double value) : raw_(from_double(value)) {}
  constexpr explicit Fixed(int value) : raw_(saturate(std::int64_t{value} * kOne)) {}

  static constexpr Fixed from_raw(std::int32_t raw) {
    Fixed f;
    f.raw_ = raw;
    return f;
  }
  constexpr std::int32_t raw() const { return raw_; }
  constexpr explicit operator double() const {
    return static_cast<double>(raw_) / static_cast<double>(kOne);
  }
  constexpr explicit operator float() const {
    return static_cast<float>(static_cast<double>(*this));
  }

  static constexpr Fixed max() { return from_raw(std::numeric_limits<std::int32_t>::max()); }
  static constexpr Fixed lowest() { return from_raw(std::numeric_limits<std::int32_t>::min()); }
  static constexpr Fixed epsilon() { return from_raw(1); }

  friend constexpr Fixed operator+(Fixed a, Fixed b) {
    return from_raw(saturate(std::int64_t{a.raw_} + b.raw_));
  }
  friend constexpr Fixed operator-(Fixed a, Fixed b) {
    return from_raw(saturate(std::int64_t{a.raw_} - b.raw_));
  }
  friend constexpr Fixed operator-(Fixed a) { return from_raw(saturate(-std::int64_t{a.raw_})); }
  friend constexpr Fixed operator*(Fixed a, Fixed b) {
    const std::int64_t product = std::int64_t{a.raw_} * b.raw_;
    return from_raw(saturate((product + (kOne >> 1)) >> FractionBits));
  }
  friend constexpr Fixed operator/(Fixed a, Fixed b) {
    if (b.raw_ == 0) {
      return a.raw_ > 0 ? max() : (a.raw_ < 0 ? lowest() : Fixed());
    }
    return from_raw(saturate((std::int64_t{a.raw_} * kOne) / b.raw_));
  }
  Fixed& operator+=(Fixed b) { return *this = *this + b; }
  Fixed& operator-=(Fixed b) { return *this = *this - b; }
  Fixed& operator*=(Fixed b) { return *this = *this * b; }
  Fixed& operator/=(Fixed b) { return *this = *this / b; }

  friend constexpr bool operator==(Fixed a, Fixed b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Fixed a, Fixed b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Fixed a, Fixed b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator<=(Fixed a, Fixed b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>(Fixed a, Fixed b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator>=(Fixed a, Fixed b) { return a.raw_ >= b.raw_; }

  // The scalar_math.hpp vocabulary, found by argument-dependent lookup.
  friend constexpr Fixed abs(Fixed a) { return a.raw_ < 0 ? -a : a; }
  friend constexpr Fixed floor(Fixed a) {  // two's complement: clearing the fraction floors
    return from_raw(a.raw_ & ~((std::int32_t{1} << FractionBits) - 1));
  }
  friend constexpr bool is_finite(Fixed) { return true; }
  friend constexpr bool is_nan(Fixed) { return false; }
  friend constexpr bool is_positive_infinity(Fixed) { return false; }
  friend Fixed sqrt(Fixed a) { return square_root(a); }
  friend Fixed exp(Fixed a) { return exponential(a); }

 private:
  static constexpr std::int32_t saturate(std::int64_t value) {
    if (value > std::numeric_limits<std::int32_t>::max()) {
      return std::numeric_limits<std::int32_t>::max();
    }
    if (value < std::numeric_limits<std::int32_t>::min()) {
      return std::numeric_limits<std::int32_t>::min();
    }
    return static_cast<std::int32_t>(value);
  }

  static constexpr std::int32_t from_double(double value) {
    if (!(value == value)) {
      return 0;
    }
    const double scaled = value * static_cast<double>(kOne);
    if (scaled >= 2147483647.0) {
      return std::numeric_limits<std::int32_t>::max();
    }
    if (scaled <= -2147483648.0) {
      return std::numeric_limits<std::int32_t>::min();
    }
    return static_cast<std::int32_t>(scaled < 0 ? scaled - 0.5 : scaled + 0.5);
  }

  static Fixed square_root(Fixed a) {
    if (a.raw_ <= 0) {
      return Fixed();
    }
    // isqrt(raw·2^F): the result has F fractional bits again.
    std::uint64_t remainder = static_cast<std::uint64_t>(a.raw_) << FractionBits;
    std::uint64_t root = 0;
    std::uint64_t bit = std::uint64_t{1} << 62;
    while (bit > remainder) {
      bit >>= 2;
    }
    while (bit != 0) {
      if (remainder >= root + bit) {
        remainder -= root + bit;
        root = (root >> 1) + bit;
      } else {
        root >>= 1;
      }
      bit >>= 2;
    }
    return from_raw(saturate(static_cast<std::int64_t>(root)));
  }

  static Fixed exponential(Fixed a) {
    // e^x = 2^(x·log₂e) = 2^k · 2^f with k = floor, f ∈ [0, 1).
    constexpr std::int32_t kLog2E = static_cast<std::int32_t>(1.4426950408889634 * (1LL << 30));
    const std::int64_t y = (std::int64_t{a.raw_} * kLog2E) >> 30;  // Q.F (one SMULL)
    const std::int64_t k = y >> FractionBits;                      // floor (arithmetic shift)
    const std::int64_t f = y - (k << FractionBits);                // [0, 2^F)
    if (k >= 31 - FractionBits) {
      return max();
    }
    if (k < -FractionBits - 1) {
      return Fixed();
    }
    // 2^f = e^(f·ln2) on [0, 1) by Horner on the degree-9 Taylor polynomial in Q.30: every
    // product is int32 × int32 (one SMULL on Cortex-M3), no division (remainder < 1e-8).
    constexpr std::int32_t kLn2 = static_cast<std::int32_t>(0.6931471805599453 * (1LL << 30));
    const auto t = static_cast<std::int32_t>(
        (std::int64_t{static_cast<std::int32_t>(f << (30 - FractionBits))} * kLn2) >>
        30);  // f·ln2, Q.30
    constexpr std::int32_t kInverseFactorial[10] = {1 << 30,  1 << 30, 1 << 29, 178956971,
                                                    44739243, 8947849, 1491308, 213044,
                                                    26631,    2959};  // 2^30/n!
    std::int32_t sum = kInverseFactorial[9];
    for (int n = 8; n >= 0; --n) {
      sum = kInverseFactorial[n] + static_cast<std::int32_t>((std::int64_t{sum} * t) >> 30);
    }
    // sum ∈ [1, 2) in Q.30; scale by 2^k and drop to Q.F, rounding.
    const int shift = 30 - FractionBits - static_cast<int>(k);
    const std::int64_t wide = sum;
    const std::int64_t scaled =
        shift > 0 ? (wide + (std::int64_t{1} << (shift - 1))) >> shift : wide << -shift;
    return from_raw(saturate(scaled));
  }

  std::int32_t raw_ = 0;
};

using Q7_24 = Fixed<24>;

}  // namespace wiper

namespace Eigen {

template <int F>
struct NumTraits<wiper::Fixed<F>> : GenericNumTraits<wiper::Fixed<F>> {
  using Real = wiper::Fixed<F>;
  using NonInteger = wiper::Fixed<F>;
  using Literal = wiper::Fixed<F>;
  using Nested = wiper::Fixed<F>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 0,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 2
  };
  static inline Real epsilon() { return Real::epsilon(); }
  static inline Real dummy_precision() { return Real::from_raw(1 << (F / 2)); }
  static inline Real highest() { return Real::max(); }
  static inline Real lowest() { return Real::lowest(); }
  static inline int digits10() { return (F * 3) / 10; }
};

}  // namespace Eigen
