#pragma once

// Strokes for the library's and the records' tests: kernel models and hulls of any size within
// the board's capacities, told apart by a seed.
#include <array>
#include <cmath>

#include "stroke_library.hpp"

namespace wiper::firmware::test {

/// A stroke of `kernels` per axis and `hull` vertices (an ellipse 20 × 10 cm), its weights,
/// period (1 + seed/4 s) and nRMS set by `seed`.
inline Primitive stroke(int seed, std::size_t kernels = kMaxKernels,
                        std::size_t hull = kMaxHullVertices) {
  Primitive p;
  std::array<GaussKernel<float>, kMaxKernels> k{};
  for (std::size_t axis = 0; axis < 2; ++axis) {
    for (std::size_t i = 0; i < kernels; ++i) {
      const float c = static_cast<float>(i) / static_cast<float>(kernels);
      k[i] = {0.01f * static_cast<float>(seed + 1) * (axis == 0 ? 1.0f : -1.0f), 30.0f * c, 30.0f};
    }
    p.models[axis] = Model::create(std::span(k.data(), kernels)).value();
  }
  p.period_s = 1.0f + 0.25f * static_cast<float>(seed);
  p.nrms = 0.001f * static_cast<float>(seed + 1);
  for (std::size_t i = 0; i < hull; ++i) {
    const float a = 6.2831853f * static_cast<float>(i) / static_cast<float>(hull);
    (void)p.hull.push_back(Point2<float>(0.1f * std::cos(a), 0.05f * std::sin(a)));
  }
  return p;
}

/// A name known to be valid.
inline StrokeName name(const char* text) {
  return StrokeName::parse(text).value();
}

/// The same stroke: the models agree at 20 phases, the periods and the hulls' sizes.
inline bool same_stroke(const Primitive& a, const Primitive& b) {
  for (int k = 0; k < 20; ++k) {
    const float phase = static_cast<float>(k) / 20.0f;
    if (a.models[0].evaluate(phase) != b.models[0].evaluate(phase) ||
        a.models[1].evaluate(phase) != b.models[1].evaluate(phase)) {
      return false;
    }
  }
  return a.period_s == b.period_s && a.hull.size() == b.hull.size();
}

}  // namespace wiper::firmware::test
