// Cost of one trajectory-generator step (Fig. 3: oscillator, 2 DOF × 25 kernels, H, filter) in
// float, double and Q7.24. Prints figures, asserts nothing. On the host it also counts heap
// allocations per step (malloc/new are wrapped in allocation_counter.cpp).
//
//   host:  generator_bench [--only float|double|q24 --steps N]   (the second form for callgrind)
//   QEMU:  scripts/bench (under -icount shift=0: ns/step reads as instructions/step)

#include <cstring>

#include "algo/core/fixed_point.hpp"
#include "algo/primitives/trajectory_generator.hpp"
#include "bench.hpp"
#include "stroke_models.hpp"

#if defined(WIPER_HOST_BENCH)
#include <cstdlib>
namespace wiper::bench {
long allocations();  // allocation_counter.cpp
}
#endif

namespace {

constexpr std::size_t kKernels = 25;

template <typename Scalar>
using Generator = wiper::TrajectoryGenerator<Scalar, 2, kKernels>;

template <typename Scalar>
Generator<Scalar> make_generator() {
  const auto models = wiper::test::synthetic_stroke_models<Scalar, kKernels>();
  wiper::TrajectoryGeneratorParameters<Scalar> parameters;
  parameters.oscillator.step = Scalar(0.001);
  const wiper::PlanarTransform<Scalar> h;
  const typename Generator<Scalar>::Vector start(models[0].evaluate(Scalar(0)),
                                                 models[1].evaluate(Scalar(0)));
  return Generator<Scalar>::create(models, parameters, h, start).value();
}

// The arm follows its set-point: the measurement is the last desired position.
template <typename Scalar>
void run_steps(Generator<Scalar>& generator, std::uint32_t steps) {
  typename Generator<Scalar>::Vector measured = generator.filter().position();
  for (std::uint32_t k = 0; k < steps; ++k) {
    measured = generator.step(measured).value().desired;
  }
  wiper::bench::keep(measured);
}

template <typename Scalar>
void bench_scalar(wiper::hal::ConsoleStream& out, const char* name, std::uint32_t steps) {
  Generator<Scalar> generator = make_generator<Scalar>();
  run_steps(generator, 100);  // warm up
#if defined(WIPER_HOST_BENCH)
  const long before = wiper::bench::allocations();
#endif
  std::uint32_t repeat = 0;
  wiper::bench::measure(out, name, steps, [&] {
    ++repeat;
    run_steps(generator, 1);
  });
#if defined(WIPER_HOST_BENCH)
  out << "  heap allocations per step: "
      << wiper::hal::Decimal{static_cast<double>(wiper::bench::allocations() - before) / steps}
      << '\n';
#endif
}

}  // namespace

#if defined(WIPER_HOST_BENCH)
int main(int argc, char** argv) {
  if (argc == 5 && std::strcmp(argv[1], "--only") == 0 && std::strcmp(argv[3], "--steps") == 0) {
    const auto steps = static_cast<std::uint32_t>(std::strtoul(argv[4], nullptr, 10));
    if (std::strcmp(argv[2], "float") == 0) {
      auto g = make_generator<float>();
      run_steps(g, steps);
    } else if (std::strcmp(argv[2], "double") == 0) {
      auto g = make_generator<double>();
      run_steps(g, steps);
    } else {
      auto g = make_generator<wiper::Q7_24>();
      run_steps(g, steps);
    }
    return 0;
  }
#else
int main() {
#endif
  using namespace wiper;
  board::init();
  hal::ConsoleStream out(board::console());
  out << "generator step, 2 DOF x " << static_cast<unsigned>(kKernels) << " kernels, on "
      << board::info().name << '\n';
#if defined(WIPER_HOST_BENCH)
  {  // the counter must see an allocation, or its zeros below mean nothing
    const long before = wiper::bench::allocations();
    int* volatile probe = new int(1);  // volatile: a new/delete pair may be elided
    delete probe;
    out << "allocation counter sees a new: "
        << (wiper::bench::allocations() > before ? "yes" : "NO") << '\n';
  }
#endif
  bench_scalar<float>(out, "float", 10'000);
  bench_scalar<double>(out, "double", 10'000);
  bench_scalar<Q7_24>(out, "Q7.24", 10'000);
  board::console().flush();
  return 0;
}
