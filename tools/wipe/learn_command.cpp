#include "learn_command.hpp"

#include <array>
#include <cmath>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "algo/geometry/convex_hull.hpp"
#include "algo/primitives/kernel_fit.hpp"
#include "algo/primitives/period_extraction.hpp"
#include "command_line.hpp"
#include "csv_table.hpp"
#include "host_capacities.hpp"
#include "output_file.hpp"

namespace wiper::tools {
namespace {

constexpr std::size_t kCyclePoints = 200;  // phases of the extracted period
constexpr std::size_t kMaxGrid = kMaxLearnGrid;
constexpr std::size_t kHullSamples = 20 * kCyclePoints;  // hull samples: holds every listed phase

using Extractor = PeriodExtractor<double, 2, kMaxGrid, kCyclePoints>;
using Fit = KernelFit<double, kMaxKernels>;
using Model = Fit::Model;
using Hull = ConvexHull<double, kHullSamples>;

std::string describe(Status status) {
  switch (status) {
    case Status::too_few_samples:
      return "fewer than 16 samples";
    case Status::too_few_cycles:
      return "it repeats, but no period stands out";
    case Status::open_stroke:
      return "one stroke whose end is not near its start (or less than 1.5 cycles)";
    case Status::partial_cycle:
      return "more than one period but less than 1.5: demonstrate one stroke or several";
    case Status::constant_signal:
      return "the hand does not move";
    case Status::non_increasing_time:
      return "time stamps do not strictly increase";
    case Status::non_finite_input:
      return "a NaN or infinite value";
    case Status::over_capacity:
      return "too long (more than " + std::to_string(kMaxGrid) + " resampled points)";
    default:
      return "cannot be used";
  }
}

struct AxisFit {
  Model model;
  KernelFitReport<double> report;
  double nrms;
};

AxisFit fit_axis(Fit& fit, std::span<const double> phases, std::span<const double> cycle,
                 std::size_t kernels, const std::string& axis) {
  KernelFitOptions options;
  options.kernels = kernels;
  AxisFit result{};
  const auto report = fit.fit(phases, cycle, options, result.model);
  if (!report.ok()) {
    throw InputError("fitting " + axis + " failed: " + to_string(report.status()));
  }
  result.report = report.value();
  double low = cycle[0];
  double high = cycle[0];
  double sum = 0.0;
  for (std::size_t j = 0; j < cycle.size(); ++j) {
    const double error = result.model.evaluate(phases[j]) - cycle[j];
    sum += error * error;
    low = std::fmin(low, cycle[j]);
    high = std::fmax(high, cycle[j]);
  }
  result.nrms = std::sqrt(sum / static_cast<double>(cycle.size())) / (high - low);
  return result;
}

nlohmann::json kernels_json(const Model& model) {
  nlohmann::json kernels = nlohmann::json::array();
  for (std::size_t i = 0; i < model.size(); ++i) {
    const GaussKernel<double> k = model.kernel(i);
    kernels.push_back({{"w", k.weight}, {"c", k.center}, {"h", k.width}});
  }
  return kernels;
}

}  // namespace

nlohmann::json learn_primitive(const std::vector<double>& t, const std::vector<double>& x,
                               const std::vector<double>& y, std::size_t kernels,
                               const std::string& source) {
  const auto extractor = std::make_unique<Extractor>();
  const auto period = extractor->extract(t, {x, y});
  if (!period.ok()) {
    throw InputError("'" + source + "': " + describe(period.status()) + " (" +
                     to_string(period.status()) + ")");
  }
  std::array<double, kCyclePoints> phases{};
  for (std::size_t j = 0; j < kCyclePoints; ++j) {
    phases[j] = static_cast<double>(j) / kCyclePoints;
  }
  const auto fit = std::make_unique<Fit>();
  const AxisFit fit_x = fit_axis(*fit, phases, extractor->cycle(0), kernels, "x");
  const AxisFit fit_y = fit_axis(*fit, phases, extractor->cycle(1), kernels, "y");

  std::vector<Point2<double>> samples(kHullSamples);
  for (std::size_t j = 0; j < kHullSamples; ++j) {
    const double phase = static_cast<double>(j) / kHullSamples;
    samples[j] = Point2<double>(fit_x.model.evaluate(phase), fit_y.model.evaluate(phase));
  }
  const auto hull_builder = std::make_unique<Hull>();
  Hull::Vertices hull;
  const Status hull_status = hull_builder->compute(samples, hull);
  if (hull_status != Status::ok) {
    throw InputError(std::string("the learnt stroke has no area (") + to_string(hull_status) + ")");
  }

  const double nrms = std::fmax(fit_x.nrms, fit_y.nrms);
  nlohmann::json primitive;
  primitive["format"] = "wiper.primitive/1";
  primitive["source"] = source;
  primitive["period_s"] = period->period_s;
  primitive["kernels"] = kernels;
  primitive["cycles_found"] = period->cycles;
  primitive["nrms"] = nrms;
  primitive["variability"] = period->variability;
  primitive["drift_m"] = period->drift_m;
  primitive["closure_gap_m"] = period->closure_gap_m;
  primitive["periodicity"] = period->periodicity;
  primitive["one_stroke"] = period->one_stroke;
  for (const auto& [axis, fitted] : {std::pair{"x", &fit_x}, std::pair{"y", &fit_y}}) {
    primitive["fit"][axis] = {{"rms_m", fitted->report.rms},
                              {"least_squares_rms_m", fitted->report.least_squares_rms},
                              {"iterations", fitted->report.iterations},
                              {"evaluations", fitted->report.evaluations},
                              {"nrms", fitted->nrms}};
    primitive["parameters"][axis] = kernels_json(fitted->model);
  }
  nlohmann::json hull_json = nlohmann::json::array();
  for (const Point2<double>& p : hull) {
    hull_json.push_back({p.x(), p.y()});
  }
  primitive["hull"] = hull_json;
  nlohmann::json cycle = nlohmann::json::array();
  nlohmann::json model = nlohmann::json::array();
  for (std::size_t j = 0; j < kCyclePoints; ++j) {
    cycle.push_back({phases[j], extractor->cycle(0)[j], extractor->cycle(1)[j]});
    model.push_back({phases[j], fit_x.model.evaluate(phases[j]), fit_y.model.evaluate(phases[j])});
  }
  primitive["cycle"] = cycle;
  primitive["model"] = model;
  return primitive;
}

int run_learn(const std::vector<std::string>& arguments) {
  const CommandLine options(arguments, {"demo", "kernels", "out"});
  const std::string demo = options.required_text("demo");
  const auto kernels =
      static_cast<std::size_t>(options.integer("kernels", 25, 1, static_cast<long>(kMaxKernels)));
  const std::string out = options.text("out").value_or("primitive.json");

  const CsvTable table(demo);
  const nlohmann::json primitive =
      learn_primitive(table.column("t"), table.column("x"), table.column("y"), kernels, demo);
  write_atomically(out, primitive.dump(1));
  std::cout << learn_summary(primitive, out).dump() << '\n';
  return 0;
}

nlohmann::json learn_summary(const nlohmann::json& primitive, const std::string& out) {
  return {{"period_s", primitive["period_s"]},         {"kernels", primitive["kernels"]},
          {"cycles_found", primitive["cycles_found"]}, {"nrms", primitive["nrms"]},
          {"variability", primitive["variability"]},   {"out", out}};
}

}  // namespace wiper::tools
