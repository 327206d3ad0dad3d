// Fit time and nRMS for 10 / 25 / 50 kernels on the synthetic stroke and on recordings, each
// from the least-squares start alone and after the conjugate-gradient iterations. Prints a
// Markdown table; asserts nothing.
//
//   fit_bench [RECORDING.csv ...]

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "algo/primitives/kernel_fit.hpp"
#include "algo/primitives/period_extraction.hpp"
#include "csv_table.hpp"

namespace {

constexpr std::size_t kPoints = 200;  // the cycle resolution `wipe learn` fits
constexpr double kPi = 3.14159265358979323846;
using Fit = wiper::KernelFit<double, 64>;
using Extractor = wiper::PeriodExtractor<double, 2, 1u << 16, kPoints>;

struct Cycle {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;
};

double nrms(const Fit::Model& model, const std::vector<double>& phases,
            const std::vector<double>& values) {
  double sum = 0.0;
  double low = values[0];
  double high = values[0];
  for (std::size_t j = 0; j < values.size(); ++j) {
    const double e = model.evaluate(phases[j]) - values[j];
    sum += e * e;
    low = std::fmin(low, values[j]);
    high = std::fmax(high, values[j]);
  }
  return std::sqrt(sum / static_cast<double>(values.size())) / (high - low);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<double> phases(kPoints);
  for (std::size_t j = 0; j < kPoints; ++j) {
    phases[j] = static_cast<double>(j) / kPoints;
  }
  std::vector<Cycle> cycles;
  Cycle synthetic{"synthetic (x = 0.10 cos 2πt + 0.02 cos 6πt, y = 0.05 sin 4πt)", {}, {}};
  for (const double t : phases) {
    synthetic.x.push_back(0.10 * std::cos(2 * kPi * t) + 0.02 * std::cos(6 * kPi * t));
    synthetic.y.push_back(0.05 * std::sin(4 * kPi * t));
  }
  cycles.push_back(synthetic);
  const auto extractor = std::make_unique<Extractor>();
  for (int i = 1; i < argc; ++i) {
    const wiper::tools::CsvTable table(argv[i]);
    const auto report =
        extractor->extract(table.column("t"), {table.column("x"), table.column("y")});
    if (!report.ok()) {
      std::fprintf(stderr, "%s: %s\n", argv[i], wiper::to_string(report.status()));
      return 1;
    }
    Cycle cycle{argv[i], {}, {}};
    cycle.x.assign(extractor->cycle(0).begin(), extractor->cycle(0).end());
    cycle.y.assign(extractor->cycle(1).begin(), extractor->cycle(1).end());
    cycles.push_back(cycle);
  }

  const auto fit = std::make_unique<Fit>();
  std::printf(
      "| stroke | kernels | least squares: nRMS, ms | + 20 CG iterations: nRMS, ms | + up to 200: "
      "nRMS, iterations, ms |\n");
  std::printf("|---|---|---|---|---|\n");
  for (const Cycle& cycle : cycles) {
    for (const std::size_t kernels : {10u, 25u, 50u}) {
      constexpr std::size_t kIterations[3] = {0, 20, 200};
      double worst[3] = {0.0, 0.0, 0.0};
      double milliseconds[3] = {0.0, 0.0, 0.0};
      std::size_t iterations = 0;
      for (int mode = 0; mode < 3; ++mode) {
        wiper::KernelFitOptions options;
        options.kernels = kernels;
        options.max_iterations = kIterations[mode];
        for (const std::vector<double>* values : {&cycle.x, &cycle.y}) {
          Fit::Model model;
          const auto start = std::chrono::steady_clock::now();
          const auto report = fit->fit(phases, *values, options, model);
          milliseconds[mode] +=
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                  .count();
          if (!report.ok()) {
            std::fprintf(stderr, "fit failed: %s\n", wiper::to_string(report.status()));
            return 1;
          }
          worst[mode] = std::fmax(worst[mode], nrms(model, phases, *values));
          iterations = mode == 2 ? std::max(iterations, report->iterations) : iterations;
        }
      }
      std::printf("| %s | %zu | %.2e, %.2f | %.2e, %.1f | %.2e, %zu, %.1f |\n", cycle.name.c_str(),
                  kernels, worst[0], milliseconds[0], worst[1], milliseconds[1], worst[2],
                  iterations, milliseconds[2]);
    }
  }
  return 0;
}
