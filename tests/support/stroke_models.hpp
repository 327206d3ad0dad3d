#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "algo/primitives/kernel_model.hpp"

namespace wiper::test {

/// The synthetic stroke laid out as the fit starts it: N evenly spaced kernels of
/// width 1.25·N, weights sampled from x = 0.10·cos 2πφ + 0.02·cos 6πφ, y = 0.05·sin 4πφ.
/// The per-step cost depends on the layout (how many kernels are within the cutoff), not on
/// the weights, so benchmarks need no fit.
template <typename Scalar, std::size_t N>
std::array<KernelModel<Scalar, N>, 2> synthetic_stroke_models() {
  constexpr double kTwoPi = 6.283185307179586;
  std::array<GaussKernel<Scalar>, N> x{};
  std::array<GaussKernel<Scalar>, N> y{};
  const double width = 1.25 * static_cast<double>(N) < 12.0 ? 12.0 : 1.25 * static_cast<double>(N);
  for (std::size_t i = 0; i < N; ++i) {
    const double c = static_cast<double>(i) / static_cast<double>(N);
    x[i] = {Scalar(0.10 * std::cos(kTwoPi * c) + 0.02 * std::cos(3 * kTwoPi * c)),
            Scalar(width * c), Scalar(width)};
    y[i] = {Scalar(0.05 * std::sin(2 * kTwoPi * c)), Scalar(width * c), Scalar(width)};
  }
  return {KernelModel<Scalar, N>::create(x).value(), KernelModel<Scalar, N>::create(y).value()};
}

}  // namespace wiper::test
