#include "algo/primitives/kernel_model.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

using Kernel = wiper::GaussKernel<double>;
using Model = wiper::KernelModel<double, 8>;

// Eq. (6) as printed, for one kernel at phase φ (no periodic images).
double equation_six(const Kernel& k, double phase) {
  const double a = k.center - k.width * phase;
  return k.weight * std::exp(-0.5 * a * a);
}

Model three_kernels() {
  // Centres (c/h) at 0.2, 0.55 and 0.97: the last straddles the wrap.
  const std::array<Kernel, 3> kernels{
      {{0.08, 20.0 * 0.2, 20.0}, {-0.05, 30.0 * 0.55, 30.0}, {0.03, 25.0 * 0.97, 25.0}}};
  return Model::create(kernels).value();
}

}  // namespace

TEST_GROUP(KernelModel){};

TEST(KernelModel, IsEquationSixAwayFromTheWrap) {
  const std::array<Kernel, 1> kernel{{{0.1, 15.0 * 0.5, 15.0}}};
  const Model model = Model::create(kernel).value();
  // Equal up to the documented cutoff: a kernel is dropped beyond exp(−½·cutoff²) of its weight.
  const double cutoff = 0.1 * std::exp(-0.5 * Model::kCutoff * Model::kCutoff);
  for (double phase = 0.1; phase < 0.9; phase += 0.05) {
    DOUBLES_EQUAL(equation_six(kernel[0], phase), model.evaluate(phase), cutoff + 1e-15);
  }
}

TEST(KernelModel, AKernelNearTheWrapSeesTheNextPeriod) {
  const std::array<Kernel, 1> kernel{{{0.1, 25.0 * 0.97, 25.0}}};
  const Model model = Model::create(kernel).value();
  // Just after the wrap, the kernel centred at 0.97 is evaluated at φ + 1.
  DOUBLES_EQUAL(equation_six(kernel[0], 0.01 + 1.0), model.evaluate(0.01), 1e-15);
  DOUBLES_EQUAL(equation_six(kernel[0], 0.93), model.evaluate(0.93), 1e-15);
}

TEST(KernelModel, ValueAndSlopeAreContinuousAcrossTheWrap) {
  const Model model = three_kernels();
  const double epsilon = 1e-9;
  const double before = model.evaluate(1.0 - epsilon);
  const double after = model.evaluate(0.0);
  DOUBLES_EQUAL(before, after, 1e-9 * 10.0);  // |f'| < 10 here
  DOUBLES_EQUAL(model.derivative(1.0 - epsilon), model.derivative(0.0), 1e-5);
  CHECK(std::fabs(model.derivative(0.0)) > 0.01);  // a real slope, not a flat spot
}

TEST(KernelModel, DerivativeMatchesCentralDifferences) {
  const Model model = three_kernels();
  const double h = 1e-6;
  for (double phase = 0.01; phase < 0.99; phase += 0.0137) {
    const double numeric = (model.evaluate(phase + h) - model.evaluate(phase - h)) / (2 * h);
    DOUBLES_EQUAL(numeric, model.derivative(phase), 1e-6);
  }
}

TEST(KernelModel, KeepsTheKernelsItWasGiven) {
  const Model model = three_kernels();
  UNSIGNED_LONGS_EQUAL(3, model.size());
  DOUBLES_EQUAL(-0.05, model.kernel(1).weight, 0.0);
  DOUBLES_EQUAL(30.0 * 0.55, model.kernel(1).center, 1e-12);
  DOUBLES_EQUAL(0.97, model.center_phase(2), 1e-12);
}

TEST(KernelModel, WindowedEvaluationEqualsTheFullSum) {
  // Random kernel sets in random order: evaluate() visits only the kernels near φ, so it must
  // agree with the sum over all of them (and with Eq. (6) on the nearest image).
  wiper::test::Xorshift32 noise{99u};
  auto uniform = [&noise] { return noise.unit(); };
  for (int trial = 0; trial < 20; ++trial) {
    std::array<Kernel, 8> kernels{};
    for (Kernel& k : kernels) {
      const double width = Model::kMinimumWidth + 60.0 * uniform();
      k = {uniform() - 0.5, width * (uniform() - 0.3), width};  // centres beyond [0, 1) too
    }
    const Model model = Model::create(kernels).value();
    for (std::size_t i = 1; i < model.size(); ++i) {
      CHECK(model.center_phase(i - 1) <= model.center_phase(i));  // kept sorted
    }
    for (double phase = 0.0; phase < 1.0; phase += 0.00731) {
      double reference = 0.0;
      for (const Kernel& k : kernels) {
        for (int image = -2; image <= 2; ++image) {  // Eq. (6) at φ + n, nearest image only
          const double a = k.center - k.width * (phase + image);
          if (std::fabs(a) < 0.5 * k.width && std::fabs(a) < Model::kCutoff) {
            reference += k.weight * std::exp(-0.5 * a * a);
          }
        }
      }
      DOUBLES_EQUAL(model.evaluate_all(phase), model.evaluate(phase), 1e-14);
      DOUBLES_EQUAL(reference, model.evaluate(phase), 1e-14);
    }
  }
}

TEST(KernelModel, AWindowHintNeverChangesTheValue) {
  // The generator keeps a hint per model while the phase steps forward (and sometimes jumps):
  // the value must be the full sum whatever the hint says.
  const Model model = three_kernels();
  std::size_t hint = 12345;  // garbage at first
  double phase = 0.0;
  for (int k = 0; k < 3000; ++k) {
    phase += (k % 700 == 0) ? 0.37 : 0.0011;  // mostly small steps, now and then a jump
    phase -= std::floor(phase);
    DOUBLES_EQUAL(model.evaluate_all(phase), model.evaluate(phase, hint), 1e-15);
    CHECK(hint <= model.size());
  }
}

TEST(KernelModel, RefusesBadKernels) {
  CHECK_EQUAL(wiper::Status::empty_input, Model::create({}).status());
  const std::array<Kernel, 9> too_many{};
  CHECK_EQUAL(wiper::Status::over_capacity, Model::create(too_many).status());
  const std::array<Kernel, 1> nan{{{std::numeric_limits<double>::quiet_NaN(), 1.0, 20.0}}};
  CHECK_EQUAL(wiper::Status::non_finite_input, Model::create(nan).status());
  const std::array<Kernel, 1> wide{{{0.1, 1.0, Model::kMinimumWidth - 0.1}}};
  CHECK_EQUAL(wiper::Status::out_of_range, Model::create(wide).status());
}

TEST(KernelModel, ACentreFarBeyondAnyIntegerIsStillAPhase) {
  // c/h = ±2^70 + 1/4 is the phase 1/4 of some period (found by stored_payload_fuzz: a stored
  // centre once went through a cast to long long, undefined this far out).
  const double width = 32.0;
  const double turns = std::ldexp(1.0, 70);
  const std::array<Kernel, 2> far{
      {{1.0, width * (turns + 0.25), width}, {1.0, width * (-turns + 0.25), width}}};
  const auto model = Model::create(far);
  CHECK(model.ok());
  for (std::size_t i = 0; i < 2; ++i) {
    // 2^70 + 1/4 is not representable: the centre lands on a whole period, phase 0.
    const double phase = model->kernel(i).center / model->kernel(i).width;
    CHECK(phase >= 0.0 && phase < 1.0);
  }
  DOUBLES_EQUAL(2.0, model->evaluate_all(0.0), 1e-12);
}

TEST(KernelModel, ACentreJustBelowAWholePeriodStaysInsideItInFloat) {
  // c/h = −1.5e-11: the phase 1 − 1.5e-11 exists in double but rounds to 1 in float, which
  // is phase 0 (found by stored_payload_fuzz: the model wrote back c = h, read as another).
  using FloatModel = wiper::KernelModel<float, 4>;
  const std::array<wiper::GaussKernel<float>, 1> kernel{{{1.0f, -2.17907e6f, 1.44118e17f}}};
  const auto model = FloatModel::create(kernel);
  CHECK(model.ok());
  const float phase = model->kernel(0).center / model->kernel(0).width;
  CHECK(phase >= 0.0f && phase < 1.0f);
  const std::array<wiper::GaussKernel<float>, 1> again{{model->kernel(0)}};
  const auto remade = FloatModel::create(again);
  CHECK(remade.ok());
  CHECK(remade->kernel(0).center == model->kernel(0).center);
}

TEST(KernelModel, CentresEqualInFloatKeepTheirGivenOrder) {
  // c = 7.9560003 and 7.9559999 over h = 15.6: phases 0.51000001 and 0.50999998 in double, the
  // same float (found by stored_payload_fuzz: sorted by the double phase, a stored model read
  // back with its two kernels swapped, so it wrote back as another record).
  using FloatModel = wiper::KernelModel<float, 4>;
  const float width = 0x1.f33334p+3f;
  const std::array<wiper::GaussKernel<float>, 2> kernels{
      {{1.0f, 0x1.fd2f1cp+2f, width}, {2.0f, 0x1.fd2f1ap+2f, width}}};
  const auto model = FloatModel::create(kernels);
  CHECK(model.ok());
  CHECK_EQUAL(1.0f, model->kernel(0).weight);  // the given order, the tie in float
  CHECK_EQUAL(2.0f, model->kernel(1).weight);
  const std::array<wiper::GaussKernel<float>, 2> again{{model->kernel(0), model->kernel(1)}};
  const auto remade = FloatModel::create(again);
  CHECK(remade.ok());
  for (std::size_t i = 0; i < 2; ++i) {
    CHECK_EQUAL(model->kernel(i).weight, remade->kernel(i).weight);
    CHECK_EQUAL(model->kernel(i).center, remade->kernel(i).center);
  }
}
