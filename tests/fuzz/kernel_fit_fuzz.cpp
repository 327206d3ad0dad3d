// The kernel fit (LEARN's second stage, Eq. (6), the board's 25-kernel fit) on arbitrary
// samples: a typed error with the model untouched, or a model that evaluates finite everywhere
// and whose RMS error, recomputed here from the model itself (Eq. (6) summed in double), is
// the one the fit reports; the conjugate gradient never ends worse than its least-squares
// start. The iterations are capped at a few per run (the board runs up to 200): each is the
// same code, and a run stays fast enough for millions.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "algo/primitives/kernel_fit.hpp"
#include "fuzz_check.hpp"
#include "fuzz_input.hpp"
#include "stroke_learner.hpp"

namespace firmware = wiper::firmware;

namespace {

constexpr std::size_t kMaxSamples = firmware::StrokeLearner::kCyclePoints;
using Fit = wiper::KernelFit<float, firmware::kMaxKernels>;
using Model = Fit::Model;

// Arbitrary phases and values, or evenly spaced phases (the board's) with a smooth cycle of
// three harmonics nudged sample by sample.
std::size_t read_samples(wiper::fuzz::FuzzInput& in, std::span<float> phases,
                         std::span<float> values) {
  const std::size_t n = in.byte() % (phases.size() + 1);
  const std::uint8_t mode = in.byte();
  std::array<float, 6> harmonics{};
  for (float& h : harmonics) {
    h = 0.3f * (in.unit() - 0.5f);
  }
  for (std::size_t j = 0; j < n; ++j) {
    phases[j] = (mode & 1) != 0 ? in.raw_float() : static_cast<float>(j) / static_cast<float>(n);
    if ((mode & 2) != 0) {
      values[j] = in.raw_float();
    } else {
      const float w = 6.2831853f * phases[j];
      values[j] = harmonics[0] * std::cos(w) + harmonics[1] * std::sin(w) +
                  harmonics[2] * std::cos(2.0f * w) + harmonics[3] * std::sin(2.0f * w) +
                  harmonics[4] * std::cos(3.0f * w) + harmonics[5] * std::sin(3.0f * w) +
                  0.01f * (in.unit() - 0.5f);
    }
  }
  return n;
}

double model_rms(const Model& model, std::span<const float> phases, std::span<const float> values) {
  double sum = 0.0;
  for (std::size_t j = 0; j < phases.size(); ++j) {
    const double error =
        static_cast<double>(model.evaluate_all(phases[j])) - static_cast<double>(values[j]);
    sum += error * error;
  }
  return std::sqrt(sum / static_cast<double>(phases.size()));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) {
    return 0;
  }
  wiper::fuzz::FuzzInput in{data, size};
  wiper::KernelFitOptions options;
  options.kernels = in.byte() % (firmware::kMaxKernels + 3);  // 0 and beyond capacity included
  options.max_iterations = in.byte() % 5;
  static std::array<float, kMaxSamples> phases{};
  static std::array<float, kMaxSamples> values{};
  const std::size_t n = read_samples(in, phases, values);
  const std::span<const float> p = std::span(phases).first(n);
  const std::span<const float> v = std::span(values).first(n);

  static Fit fit;
  // A model from an earlier fit, to see that a refusal leaves it as it was.
  static const wiper::GaussKernel<float> earlier_kernel{0.5f, 12.0f, 20.0f};
  Model model = Model::create(std::span(&earlier_kernel, 1)).value();
  const auto report = fit.fit(p, v, options, model);
  if (!report.ok()) {
    FUZZ_CHECK(wiper::to_string(report.status()) != nullptr);
    FUZZ_CHECK(model.size() == 1 && model.kernel(0).weight == earlier_kernel.weight &&
               model.kernel(0).width == earlier_kernel.width);
    return 0;
  }
  FUZZ_CHECK(model.size() == options.kernels);
  FUZZ_CHECK(report->iterations <= options.max_iterations);
  const double rms = static_cast<double>(report->rms);
  const double start = static_cast<double>(report->least_squares_rms);
  FUZZ_CHECK(std::isfinite(rms) && rms >= 0.0 && std::isfinite(start));
  FUZZ_CHECK(rms <= start * (1.0 + 1e-4) + 1e-30);
  double peak = 0.0;
  for (const float value : v) {
    peak = std::fmax(peak, std::fabs(static_cast<double>(value)));
  }
  // The fit squares its errors in float: below sqrt(FLT_MIN) ~ 1e-19 they underflow to zero.
  FUZZ_CHECK(std::fabs(model_rms(model, p, v) - rms) <= 1e-3 * peak + 1e-3 * rms + 1e-18);
  for (int k = 0; k < 64; ++k) {
    FUZZ_CHECK(std::isfinite(model.evaluate(static_cast<float>(k) / 64.0f)));
  }
  return 0;
}
