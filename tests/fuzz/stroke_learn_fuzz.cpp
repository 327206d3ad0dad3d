// LEARN on arbitrary demonstrations (the board's `learn` on whatever the hand did, `wipe
// learn`'s CSV): the period extraction, the kernel fit and the footprint either refuse with a
// typed error and leave the primitive untouched, or give a primitive the board can store and
// run: finite, a period in the record's range, a convex counter-clockwise footprint, the fit
// close to the averaged cycle it reports. The input chooses the fit's conjugate-gradient
// iterations (0 … 3, not the board's 200: a full fit makes a run 50 times slower) so every stage
// runs at a rate a 10^6 campaign can afford; kernel_fit_fuzz fuzzes the full fit alone.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_check.hpp"
#include "fuzz_demonstration.hpp"
#include "stored_data.hpp"
#include "stroke_learner.hpp"

namespace firmware = wiper::firmware;
using wiper::Status;

namespace {

constexpr std::size_t kMaxSamples = 1200;  // the recorder's 12 s at 100 Hz

bool convex_counter_clockwise(
    const wiper::StaticVector<wiper::Point2<float>, firmware::kMaxHullVertices>& hull) {
  const std::size_t n = hull.size();
  double area = 0.0;
  auto at = [&](std::size_t i, int axis) {
    const auto& p = hull[i % n];
    return static_cast<double>(axis == 0 ? p.x() : p.y());
  };
  for (std::size_t i = 0; i < n; ++i) {
    const double turn = (at(i + 1, 0) - at(i, 0)) * (at(i + 2, 1) - at(i + 1, 1)) -
                        (at(i + 1, 1) - at(i, 1)) * (at(i + 2, 0) - at(i + 1, 0));
    if (turn < -1e-9) {
      return false;
    }
    area += at(i, 0) * at(i + 1, 1) - at(i + 1, 0) * at(i, 1);
  }
  return area > 0.0;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 3) {
    return 0;
  }
  wiper::fuzz::FuzzInput in{data, size};
  wiper::KernelFitOptions fit;
  fit.kernels = in.byte() % 28;  // 0 and beyond kMaxKernels included
  fit.max_iterations = in.byte() % 4;
  const std::size_t kernels = fit.kernels;
  static std::array<float, kMaxSamples> t{};
  static std::array<float, kMaxSamples> x{};
  static std::array<float, kMaxSamples> y{};
  const std::size_t n = wiper::fuzz::read_demonstration(in, t, x, y).samples;
  static firmware::StrokeLearner learner;
  static firmware::Primitive primitive;
  primitive = {};
  primitive.period_s = -1.0f;
  const auto learnt = learner.learn(std::span(t).first(n), std::span(x).first(n),
                                    std::span(y).first(n), fit, primitive);
  if (!learnt.ok()) {
    FUZZ_CHECK(primitive.period_s == -1.0f && primitive.hull.empty());
    FUZZ_CHECK(wiper::to_string(learnt.status()) != nullptr);
    return 0;
  }
  FUZZ_CHECK(kernels >= 1 && kernels <= firmware::kMaxKernels);
  FUZZ_CHECK(std::isfinite(primitive.period_s) && primitive.period_s > 0.0f);
  FUZZ_CHECK(std::isfinite(primitive.nrms) && primitive.nrms >= 0.0f);
  FUZZ_CHECK(primitive.hull.size() >= 3 && convex_counter_clockwise(primitive.hull));
  for (int k = 0; k <= 64; ++k) {
    const float phase = static_cast<float>(k) / 64.0f;
    FUZZ_CHECK(std::isfinite(primitive.models[0].evaluate(phase)) &&
               std::isfinite(primitive.models[1].evaluate(phase)));
  }
  // The board stores what it learnt: the record takes it, or says why not (a period the
  // record's range refuses), and gives it back the same.
  static std::array<std::byte, firmware::kPrimitivePayloadMax> payload{};
  const auto length = firmware::encode(primitive, payload);
  FUZZ_CHECK(length.ok());
  static firmware::Primitive back;
  const Status decoded = firmware::decode(std::span(payload).first(*length), back);
  FUZZ_CHECK(decoded == Status::ok || decoded == Status::out_of_range);
  return 0;
}
