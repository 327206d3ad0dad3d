#include "stroke_learner.hpp"

#include <cmath>

namespace wiper::firmware {
namespace {

// The fit's error over the averaged period, normalised by the axis's peak-to-peak.
float normalised_rms(const Model& model, std::span<const float> phases,
                     std::span<const float> cycle) {
  float low = cycle[0];
  float high = cycle[0];
  float sum = 0.0f;
  for (std::size_t j = 0; j < cycle.size(); ++j) {
    const float error = model.evaluate(phases[j]) - cycle[j];
    sum += error * error;
    low = std::fmin(low, cycle[j]);
    high = std::fmax(high, cycle[j]);
  }
  const float range = high - low;
  return range > 0.0f ? std::sqrt(sum / static_cast<float>(cycle.size())) / range : 0.0f;
}

}  // namespace

Result<LearnReport> StrokeLearner::learn(std::span<const float> t, std::span<const float> x,
                                         std::span<const float> y, std::size_t kernels,
                                         Primitive& out) {
  if (kernels < 1) {
    return Status::out_of_range;
  }
  if (kernels > kMaxKernels) {
    return Status::over_capacity;
  }
  PeriodExtractionOptions options;
  options.max_grid_rate_hz = kGridRateHz;
  const Result<PeriodReport> period = extractor_.extract(t, {x, y}, options);
  WIPER_TRY(period.status());
  for (std::size_t j = 0; j < kCyclePoints; ++j) {
    phases_[j] = static_cast<float>(j) / static_cast<float>(kCyclePoints);
  }
  KernelFitOptions fit_options;
  fit_options.kernels = kernels;
  result_ = Primitive{};
  for (std::size_t axis = 0; axis < 2; ++axis) {
    const std::span<const float> cycle = extractor_.cycle(static_cast<int>(axis));
    WIPER_TRY(fit_.fit(phases_, cycle, fit_options, result_.models[axis]).status());
    result_.nrms = std::fmax(result_.nrms, normalised_rms(result_.models[axis], phases_, cycle));
  }
  result_.period_s = static_cast<float>(period->period_s);

  // The footprint: the hull of the fitted stroke over one period, simplified.
  for (std::size_t j = 0; j < kFootprintSamples; ++j) {
    const float phase = static_cast<float>(j) / static_cast<float>(kFootprintSamples);
    samples_[j] =
        Point2<float>(result_.models[0].evaluate(phase), result_.models[1].evaluate(phase));
  }
  WIPER_TRY(hull_.compute(samples_, hull_vertices_));
  if (hull_vertices_.size() < 3) {
    return Status::degenerate_input;
  }
  WIPER_TRY(simplifier_.simplify(hull_vertices_.span(), result_.hull));
  out = result_;
  return LearnReport{period.value(), kernels};
}

}  // namespace wiper::firmware
