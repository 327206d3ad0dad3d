// Costs of the building blocks the 1 kHz loop will use, per board. Prints figures, asserts
// nothing. Run all boards with scripts/bench.

#include <Eigen/Dense>
#include <cmath>

#include "bench.hpp"

int main() {
  using namespace wiper;
  board::init();
  hal::ConsoleStream out(board::console());
  out << "platform bench on " << board::info().name << " (" << board::info().cpu << ")\n";

  volatile float input = 0.25f;
  bench::measure(out, "measurement overhead (empty body)", 10'000, [] {});
  bench::measure(out, "float exp", 2'000, [&] { bench::keep(std::exp(input)); });
  bench::measure(out, "double exp", 2'000,
                 [&] { bench::keep(std::exp(static_cast<double>(input))); });
  bench::measure(out, "Matrix3f * Vector3f", 2'000, [&] {
    const float x = input;
    const Eigen::Matrix3f m = Eigen::Matrix3f::Constant(x);
    bench::keep(Eigen::Vector3f(m * Eigen::Vector3f::Constant(x)));
  });
  bench::measure(out, "Matrix<float,6,7> J*J^T + LDLT solve", 200, [&] {
    const float x = input;
    Eigen::Matrix<float, 6, 7> jacobian;
    for (int i = 0; i < jacobian.size(); ++i) {
      jacobian.data()[i] = x + 0.1f * static_cast<float>(i % 7) + (i % 6 == 0 ? 1.0f : 0.0f);
    }
    Eigen::Matrix<float, 6, 6> jjt = jacobian * jacobian.transpose();
    jjt.diagonal().array() += 0.01f;  // damping, as a damped least-squares solve would add
    bench::keep(Eigen::Matrix<float, 6, 1>(jjt.ldlt().solve(Eigen::Matrix<float, 6, 1>::Ones())));
  });
  board::console().flush();
  return 0;
}
