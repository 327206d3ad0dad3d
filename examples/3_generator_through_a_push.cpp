// Tutorial 3: run the trajectory generator through a push (the paper's §II-C, Fig. 7). A
// circle is fitted with kernels (Eq. (6)), one phase oscillator drives both axes (Eq. (4)),
// the transform H places the stroke (Eq. (7)) and the filter smooths it (Eqs. (8)-(9)). The
// arm follows the set-point, except for a second in which a person holds it 5 cm away: the
// tracking error brakes the phase to a stop, and the stroke resumes where it was.
#include <array>
#include <cmath>
#include <cstdio>
#include <memory>

#include "algo/primitives/kernel_fit.hpp"
#include "algo/primitives/trajectory_generator.hpp"

int main() {
  constexpr std::size_t kKernels = 25;
  constexpr std::size_t kPhases = 200;
  using Generator = wiper::TrajectoryGenerator<double, 2, kKernels>;

  // The stroke: a circle of 5 cm radius, fitted per axis.
  std::array<double, kPhases> phases{};
  std::array<std::array<double, kPhases>, 2> circle{};
  for (std::size_t j = 0; j < kPhases; ++j) {
    phases[j] = static_cast<double>(j) / kPhases;
    circle[0][j] = 0.05 * std::cos(6.283185307179586 * phases[j]);
    circle[1][j] = 0.05 * std::sin(6.283185307179586 * phases[j]);
  }
  const auto fit = std::make_unique<wiper::KernelFit<double, kKernels>>();
  Generator::Models models;
  for (std::size_t axis = 0; axis < 2; ++axis) {
    if (!fit->fit(phases, circle[axis], {}, models[axis]).ok()) {
      return 1;
    }
  }

  // 1 kHz, a period of 1.5 s, H: the stroke centred at (0.3, 0.2) on the table.
  wiper::TrajectoryGeneratorParameters<double> parameters;
  parameters.oscillator.step = 0.001 / 1.5;
  const auto placed = wiper::PlanarTransform<double>::create(0.3, 0.2, 0.0, 1.0).value();
  const Generator::Vector start = placed.apply(Generator::Vector(0.05, 0.0));
  wiper::Result<Generator> generator = Generator::create(models, parameters, placed, start);
  if (!generator.ok()) {
    std::fprintf(stderr, "generator: %s\n", wiper::to_string(generator.status()));
    return 1;
  }

  Generator::Vector arm = start;
  double progress = 0.0;  // periods: wraps + φ
  double at_push = 0.0;
  double at_release = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const bool pushed = k >= 2000 && k < 3000;
    const Generator::Vector measured =
        pushed ? Generator::Vector(arm + Generator::Vector(0.05, 0)) : arm;
    const auto step = generator->step(measured);
    if (!step.ok()) {
      return 1;
    }
    progress = std::floor(progress) + (step->wrapped ? 1.0 : 0.0) + step->phase;
    if (!pushed) {
      arm = step->desired;  // a stiff arm follows the set-point; a pushed one is held
    }
    at_push = k == 2000 ? progress : at_push;
    at_release = k == 2999 ? progress : at_release;
  }
  const double per_second = parameters.oscillator.step / 0.001;
  std::printf("unbraked a second is %.3f of a period; the 1 s push moved the phase %.4f\n",
              per_second, at_release - at_push);
  std::printf("after 6 s, %.3f periods: the 5 s the arm followed (%.3f)\n", progress,
              5.0 * per_second);
  return at_release - at_push < 0.01 ? 0 : 1;
}
