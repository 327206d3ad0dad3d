#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "algo/geometry/convex_hull.hpp"
#include "algo/geometry/hull_simplification.hpp"
#include "algo/primitives/kernel_fit.hpp"
#include "algo/primitives/period_extraction.hpp"
#include "stored_data.hpp"

namespace wiper::firmware {

/// What LEARN found besides the primitive, for the console.
struct LearnReport {
  PeriodReport period{};
  std::size_t kernels = 0;
};

/// LEARN (§II): one period cut out of the demonstration and averaged (PeriodExtractor), a
/// kernel model fitted per axis (Eq. (6), KernelFit), and the stroke's convex footprint,
/// simplified for the planner. Every buffer is a member (about 40 KiB): one static learner,
/// run from the background, never inside the control tick.
class StrokeLearner {
 public:
  static constexpr std::size_t kMaxGrid = kMaxLearnGrid;  ///< resampled points
  static constexpr std::size_t kCyclePoints = 200;        ///< phases of the averaged period
  static constexpr double kGridRateHz = 50.0;
  static constexpr std::size_t kFootprintSamples = 256;  ///< phases the hull is taken over

  /// `t`, `x`, `y`: the recording (the recorder's, time-ordered, table plane metres).
  /// `kernels` per axis, 1 … kMaxKernels. The extractor's and the fit's errors pass through
  /// (too_few_cycles, constant_signal, …); degenerate_input if the stroke encloses no area
  /// (its footprint narrower than 10⁻⁴ of its length).
  /// `out` is written only on ok.
  Result<LearnReport> learn(std::span<const float> t, std::span<const float> x,
                            std::span<const float> y, std::size_t kernels, Primitive& out) {
    KernelFitOptions fit;
    fit.kernels = kernels;
    return learn(t, x, y, fit, out);
  }

  /// The same with the fit's options whole: fewer conjugate-gradient iterations run every stage
  /// at a fraction of the cost (stroke_learn_fuzz); the board uses the defaults.
  Result<LearnReport> learn(std::span<const float> t, std::span<const float> x,
                            std::span<const float> y, const KernelFitOptions& fit, Primitive& out);

 private:
  using Extractor = PeriodExtractor<float, 2, kMaxGrid, kCyclePoints>;
  using Fit = KernelFit<float, kMaxKernels>;
  using Hull = ConvexHull<float, kFootprintSamples>;
  using Simplifier = HullSimplifier<float, kFootprintSamples, kMaxHullVertices>;

  Extractor extractor_;
  Fit fit_;
  Hull hull_;
  Simplifier simplifier_;
  std::array<float, kCyclePoints> phases_{};
  std::array<Point2<float>, kFootprintSamples> samples_{};
  Hull::Vertices hull_vertices_;
  Primitive result_;
};

}  // namespace wiper::firmware
