// The plan's timing, worked out in the background (off the tick): the period its strokes run
// at and how long it takes. Built for size on targets (firmware/CMakeLists.txt).
#include <cmath>

#include "algo/control/plan_duration.hpp"
#include "application.hpp"

namespace wiper::firmware {

float Application::running_period_s() const {
  float scale_max = 0.0f;
  for (const ExecutionCopy<float>& copy : plan_.copies) {
    scale_max = std::fmax(scale_max, copy.scale);
  }
  // The bench's speed: the fraction of the filter's speed limit the strokes keep within.
  return Controller::Executor::period_within_limits(
      primitive_.models, primitive_.period_s, scale_max,
      TrajectoryGeneratorParameters<float>{}.filter, settings_.speed);
}

Result<double> Application::plan_duration_s(const Point2<float>& from) const {
  Result<PlanDurationEstimator<float>> estimator =
      PlanDurationEstimator<float>::create(running_period_s(), {});
  WIPER_TRY(estimator.status());
  WIPER_TRY(estimator->begin(from));
  for (const ExecutionCopy<float>& copy : plan_.copies) {
    const Result<Point2<float>> entry =
        Loop::Plan::entry_point_of(primitive_.models, copy, primitive_.anchor());
    WIPER_TRY(entry.status());
    WIPER_TRY(
        estimator->add_copy(plan_.via.span().subspan(copy.first_via, copy.via_count), *entry));
  }
  return estimator->duration().total_s();
}

}  // namespace wiper::firmware
