#pragma once

#include "algo/control/plan_executor.hpp"
#include "stroke_models.hpp"

// The plan executor's tests' stroke (tests/support/stroke_models.hpp) and generator, in double.
namespace wiper::test::executor {

inline constexpr std::size_t kKernels = 16;
using Executor = PlanExecutor<double, kKernels, 8, 8>;
using Plan = Executor::Plan;
using Point = Executor::Point;
using Copy = ExecutionCopy<double>;

inline constexpr double kPeriod = 4.0;  // slow enough for the filter's 0.5 m/s on this stroke

inline TrajectoryGeneratorParameters<double> parameters() {
  TrajectoryGeneratorParameters<double> p;
  p.oscillator.step = 0.001 / kPeriod;
  return p;
}

inline Executor::Generator::Models models() {
  return synthetic_stroke_models<double, kKernels>();
}

/// The stroke's phase-0 point.
inline Point stroke_anchor() {
  const auto m = models();
  return Point(m[0].evaluate(0.0), m[1].evaluate(0.0));
}

}  // namespace wiper::test::executor
