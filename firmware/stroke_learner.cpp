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

// A footprint narrower than this fraction of its length is a line, not an area: what a stroke
// along one direction gives (a single kernel per axis traces a segment), its float hull a
// sliver of rounding noise the planner cannot tile.
constexpr float kMinFootprintWidthOverLength = 1e-4f;

// Whether a convex polygon encloses an area: twice its area against its bounding box's longer
// side squared (a rectangle L × w gives 2w/L).
bool encloses_area(std::span<const Point2<float>> polygon) {
  float twice_area = 0.0f;
  float min_x = polygon[0].x();
  float max_x = min_x;
  float min_y = polygon[0].y();
  float max_y = min_y;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Point2<float>& a = polygon[i];
    const Point2<float>& b = polygon[(i + 1) % polygon.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
    min_x = std::fmin(min_x, a.x());
    max_x = std::fmax(max_x, a.x());
    min_y = std::fmin(min_y, a.y());
    max_y = std::fmax(max_y, a.y());
  }
  const float length = std::fmax(max_x - min_x, max_y - min_y);
  return twice_area > 2.0f * kMinFootprintWidthOverLength * length * length;
}

}  // namespace

Result<LearnReport> StrokeLearner::learn(std::span<const float> t, std::span<const float> x,
                                         std::span<const float> y, const KernelFitOptions& fit,
                                         Primitive& out) {
  const std::size_t kernels = fit.kernels;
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
  result_ = Primitive{};
  for (std::size_t axis = 0; axis < 2; ++axis) {
    const std::span<const float> cycle = extractor_.cycle(static_cast<int>(axis));
    WIPER_TRY(fit_.fit(phases_, cycle, fit, result_.models[axis]).status());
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
  if (!encloses_area(result_.hull.span())) {
    return Status::degenerate_input;
  }
  out = result_;
  return LearnReport{period.value(), kernels};
}

}  // namespace wiper::firmware
