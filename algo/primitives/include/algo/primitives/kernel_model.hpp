#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"

namespace wiper {

/// One Gauss kernel of Eq. (6): w·exp(−½(c − h·φ)²). Its centre in phase is c/h, its width 1/h.
template <typename Scalar>
struct GaussKernel {
  Scalar weight;  ///< w
  Scalar center;  ///< c
  Scalar width;   ///< h (a concentration: larger is narrower)
};

/// The rhythmic movement of one degree of freedom as a sum of Gauss kernels over the phase,
/// Eq. (6): f(φ) = Σᵢ wᵢ·exp(−½(cᵢ − hᵢφ)²).
///
/// Eq. (6) alone is not periodic: a kernel near φ = 1 would be cut off at the wrap to 0. Here
/// each kernel sees the nearest periodic image of φ: cᵢ − hᵢ(φ + n) with the integer n that
/// brings φ + n within half a period of the kernel's centre cᵢ/hᵢ. With hᵢ >= kMinimumWidth a
/// kernel is dropped (below exp(−12.5) ≈ 3.7e-6 of its weight) before it gets half a period
/// away, so the model is exactly periodic: f and df/dφ are the same on both sides of the wrap.
template <typename Scalar, std::size_t MaxKernels>
class KernelModel {
 public:
  /// h >= 10 keeps a kernel's far side (half a period away, |h·½| >= 5) under the cutoff.
  static constexpr double kMinimumWidth = 10.0;
  /// Kernels with |c − h(φ + n)| above this contribute < exp(−12.5) ≈ 3.7e-6 of their weight:
  /// skipped (0.4 µm for a 10 cm weight, far below what a torque-controlled arm resolves).
  static constexpr double kCutoff = 5.0;

  /// An empty model (no kernels): evaluates to 0. Use create() for a real one.
  KernelModel() = default;

  /// empty_input for no kernels, over_capacity for more than MaxKernels, non_finite_input for
  /// NaN/Inf, out_of_range for a width below kMinimumWidth.
  static Result<KernelModel> create(std::span<const GaussKernel<Scalar>> kernels) {
    if (kernels.empty()) {
      return Status::empty_input;
    }
    if (kernels.size() > MaxKernels) {
      return Status::over_capacity;
    }
    KernelModel model;
    std::array<double, MaxKernels> phases{};
    std::array<std::size_t, MaxKernels> order{};
    for (std::size_t i = 0; i < kernels.size(); ++i) {
      const GaussKernel<Scalar>& k = kernels[i];
      if (!is_finite(k.weight) || !is_finite(k.center) || !is_finite(k.width)) {
        return Status::non_finite_input;
      }
      if (static_cast<double>(k.width) < kMinimumWidth) {
        return Status::out_of_range;
      }
      // The centre as a phase in [0, 1): the kernel is the same for c and c + n·h.
      // floor, not a cast to an integer: a stored centre can be far beyond any integer's range
      // (found by stored_payload_fuzz).
      double center_phase = static_cast<double>(k.center) / static_cast<double>(k.width);
      center_phase -= std::floor(center_phase);
      // Sorted and kept as rounded to Scalar: two centres apart in double but equal in Scalar
      // keep their given order, so the model writes back as it reads (stored_payload_fuzz).
      const auto rounded = static_cast<Scalar>(center_phase < 1.0 ? center_phase : 0.0);
      // Just under 1 in double can round to 1 in Scalar: that is phase 0 as well, so that the
      // stored phase stays in [0, 1).
      phases[i] = rounded < Scalar(1) ? static_cast<double>(rounded) : 0.0;
      order[i] = i;
    }
    // Kept sorted by centre, so evaluate() can visit only the kernels near φ.
    std::sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(kernels.size()),
              [&](std::size_t a, std::size_t b) {
                // Ties by the given order: a model made from its own kernels keeps their order.
                return phases[a] != phases[b] ? phases[a] < phases[b] : a < b;
              });
    double reach = 0.0;
    for (std::size_t i = 0; i < kernels.size(); ++i) {
      const GaussKernel<Scalar>& k = kernels[order[i]];
      model.weights_[i] = k.weight;
      model.widths_[i] = k.width;
      model.center_phases_[i] = static_cast<Scalar>(phases[order[i]]);
      reach = std::max(reach, kCutoff / static_cast<double>(k.width));
    }
    model.reach_ = static_cast<Scalar>(reach);
    model.count_ = kernels.size();
    return model;
  }

  /// The same kernels in another scalar type (e.g. a double fit run as fixed point).
  template <typename Other>
  static Result<KernelModel> converted_from(const KernelModel<Other, MaxKernels>& other) {
    std::array<GaussKernel<Scalar>, MaxKernels> kernels{};
    for (std::size_t i = 0; i < other.size(); ++i) {
      const GaussKernel<Other> k = other.kernel(i);
      kernels[i] = {static_cast<Scalar>(static_cast<double>(k.weight)),
                    static_cast<Scalar>(static_cast<double>(k.center)),
                    static_cast<Scalar>(static_cast<double>(k.width))};
    }
    return create(std::span<const GaussKernel<Scalar>>(kernels.data(), other.size()));
  }

  /// f(φ), Eq. (6) on the nearest periodic image. φ in [0, 1).
  ///
  /// The 1 kHz path: only kernels whose centre lies within the largest reach (kCutoff/h) of
  /// φ can contribute, so the sorted centres are searched for the window [φ − reach, φ + reach]
  /// (wrapping) and only the kernels in it are evaluated.
  Scalar evaluate(Scalar phase) const {
    std::size_t no_hint = count_ + 1;
    return evaluate(phase, no_hint);
  }

  /// evaluate() for a caller that steps the phase forward: `window_hint` (the caller's, one per
  /// model, any value at first) remembers where the last window started, so the next search
  /// is one or two comparisons instead of a binary search.
  Scalar evaluate(Scalar phase, std::size_t& window_hint) const {
    if (count_ == 0) {
      return Scalar(0);
    }
    // The window starts at low = φ − reach (mod 1). Kernels from the first centre >= low to
    // the end are ahead of it by centre − low; past the end the window wraps to the first
    // kernels, ahead by centre + 1 − low. centre − φ ≡ ahead − reach (mod 1) and that lies in
    // [−reach, reach) ⊂ [−½, ½): it already is the circular offset.
    Scalar low = phase - reach_;
    if (low < Scalar(0)) {
      low = low + Scalar(1);
    }
    const Scalar window = reach_ + reach_;
    const std::size_t first = window_start(low, window_hint);
    window_hint = first;
    Scalar sum = Scalar(0);
    std::size_t i = first;
    for (; i < count_; ++i) {
      const Scalar ahead = center_phases_[i] - low;
      if (!(ahead < window)) {
        return sum;
      }
      sum = sum + kernel_at(i, ahead);
    }
    const Scalar wrapped_low = low - Scalar(1);
    for (i = 0; i < first; ++i) {
      const Scalar ahead = center_phases_[i] - wrapped_low;
      if (!(ahead < window)) {
        break;
      }
      sum = sum + kernel_at(i, ahead);
    }
    return sum;
  }

  /// f(φ) summed over every kernel (no window): the reference evaluate() is tested against.
  Scalar evaluate_all(Scalar phase) const {
    Scalar sum = Scalar(0);
    for (std::size_t i = 0; i < count_; ++i) {
      sum = sum + weights_[i] * activation(i, phase).value;
    }
    return sum;
  }

  /// df/dφ at φ in [0, 1).
  Scalar derivative(Scalar phase) const {
    Scalar sum = Scalar(0);
    for (std::size_t i = 0; i < count_; ++i) {
      // d/dφ of exp(−½a²) with a = h(μ − φ): exp(−½a²)·a·h
      const Activation k = activation(i, phase);
      sum = sum + weights_[i] * k.value * k.argument * widths_[i];
    }
    return sum;
  }

  std::size_t size() const { return count_; }

  /// The kernels in Eq. (6)'s parameters, with c = h·(centre phase in [0, 1)), sorted by
  /// centre phase (create() sorts them; the sum does not depend on the order).
  GaussKernel<Scalar> kernel(std::size_t i) const {
    WIPER_ASSERT(i < count_);
    return {weights_[i], widths_[i] * center_phases_[i], widths_[i]};
  }

  /// Centre of kernel i as a phase in [0, 1).
  Scalar center_phase(std::size_t i) const {
    WIPER_ASSERT(i < count_);
    return center_phases_[i];
  }

  /// The index of the first centre >= low (count_ if none), trying `hint` and hint + 1 first.
  std::size_t window_start(Scalar low, std::size_t hint) const {
    // The window's start moves by less than a kernel spacing a step: forward (hint, hint + 1)
    // or, on a reversed stroke, backward (hint − 1), before a binary search.
    auto starts_at = [&](std::size_t candidate) {
      return candidate <= count_ && (candidate == 0 || center_phases_[candidate - 1] < low) &&
             (candidate == count_ || !(center_phases_[candidate] < low));
    };
    if (starts_at(hint)) {
      return hint;
    }
    if (starts_at(hint + 1)) {
      return hint + 1;
    }
    if (hint > 0 && starts_at(hint - 1)) {
      return hint - 1;
    }
    const Scalar* centers = center_phases_.data();
    return static_cast<std::size_t>(std::lower_bound(centers, centers + count_, low) - centers);
  }

  /// Kernel i's term at `ahead` = (its centre − window start): w·exp(−½a²), a = h·(ahead − reach).
  Scalar kernel_at(std::size_t i, Scalar ahead) const {
    const Scalar argument = widths_[i] * (ahead - reach_);
    const Scalar squared = argument * argument;
    if (squared < Scalar(kCutoff * kCutoff)) {
      return weights_[i] * exp_nonpositive(Scalar(-0.5) * squared);
    }
    return Scalar(0);
  }

  /// The shortest signed distance μ − φ on the unit circle, in [−½, ½).
  static Scalar circular_offset(Scalar center_phase, Scalar phase) {
    Scalar offset = center_phase - phase;
    if (!(offset < Scalar(0.5))) {
      offset = offset - Scalar(1);
    } else if (offset < Scalar(-0.5)) {
      offset = offset + Scalar(1);
    }
    return offset;
  }

 private:
  struct Activation {
    Scalar value;     // exp(−½a²), 0 beyond the cutoff
    Scalar argument;  // a = h·(μ − φ) on the nearest image
  };

  Activation activation(std::size_t i, Scalar phase) const {
    const Scalar argument = widths_[i] * circular_offset(center_phases_[i], phase);
    const Scalar squared = argument * argument;
    if (squared < Scalar(kCutoff * kCutoff)) {
      return {exp_nonpositive(Scalar(-0.5) * squared), argument};
    }
    return {Scalar(0), argument};
  }

  std::array<Scalar, MaxKernels> weights_{};
  std::array<Scalar, MaxKernels> widths_{};
  std::array<Scalar, MaxKernels> center_phases_{};  // sorted, in [0, 1)
  Scalar reach_{};  // the largest kCutoff/h: beyond it from φ no kernel contributes
  std::size_t count_ = 0;
};

}  // namespace wiper
