// Tutorial 1: learn a stroke (the paper's §II). A demonstration (CSV: t,x,y in seconds and
// metres) is cut into cycles and averaged into one closed period (PeriodExtractor), and each
// axis is fitted with Gauss kernels on the phase, f(φ) = Σ w ψ / Σ ψ (Eq. (6), KernelFit).
//
//   1_learn_a_stroke DEMO.csv
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "algo/primitives/kernel_fit.hpp"
#include "algo/primitives/period_extraction.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: 1_learn_a_stroke DEMO.csv\n");
    return 2;
  }
  std::ifstream csv(argv[1]);
  std::string line;
  std::getline(csv, line);  // the header: t,x,y
  std::vector<double> t, x, y;
  for (char comma = 0; std::getline(csv, line);) {
    double ti = 0, xi = 0, yi = 0;
    if (std::istringstream(line) >> ti >> comma >> xi >> comma >> yi) {
      t.push_back(ti), x.push_back(xi), y.push_back(yi);
    }
  }

  // One period out of the demonstration, on 200 phases (static capacities: no heap inside).
  constexpr std::size_t kPhases = 200;
  using Extractor = wiper::PeriodExtractor<double, 2, 1u << 16, kPhases>;
  const auto extractor = std::make_unique<Extractor>();
  const wiper::Result<wiper::PeriodReport> period = extractor->extract(t, {x, y});
  if (!period.ok()) {  // errors are values: the cause has a name
    std::fprintf(stderr, "no period: %s\n", wiper::to_string(period.status()));
    return 1;
  }
  std::printf("period %.3f s from %zu cycles (drift %.4f m removed)\n", period->period_s,
              period->cycles, period->drift_m);

  // 25 kernels per axis, the paper's N.
  std::vector<double> phases(kPhases);
  for (std::size_t j = 0; j < kPhases; ++j) {
    phases[j] = static_cast<double>(j) / kPhases;
  }
  const auto fit = std::make_unique<wiper::KernelFit<double, 25>>();
  for (int axis = 0; axis < 2; ++axis) {
    wiper::KernelModel<double, 25> model;
    const auto report = fit->fit(phases, extractor->cycle(axis), {}, model);
    if (!report.ok()) {
      std::fprintf(stderr, "no fit: %s\n", wiper::to_string(report.status()));
      return 1;
    }
    std::printf("%c: %zu kernels, RMS %.2e m, f(0) = %.4f m\n", "xy"[axis], model.size(),
                report->rms, model.evaluate(0.0));
  }
  return 0;
}
