// Ordering quality and speed: gap to Held-Karp on 100 seeded instances (N = 4..16) and the time
// to order N = 64 copies. Prints figures; asserts nothing.

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <random>

#include "algo/planner/ordering.hpp"

namespace {

template <std::size_t N>
void random_costs(wiper::TransitionCosts<double, N>& costs, std::size_t n, std::mt19937& random,
                  bool fixed_start) {
  std::uniform_real_distribution<double> x(0.0, 1.2);
  std::uniform_real_distribution<double> y(0.0, 0.8);
  std::vector<double> px(n), py(n);
  for (std::size_t i = 0; i < n; ++i) {
    px[i] = x(random);
    py[i] = y(random);
  }
  const double sx = x(random);
  const double sy = y(random);
  const auto status = costs.assign(
      n, [&](std::size_t i, std::size_t j) { return std::hypot(px[i] - px[j], py[i] - py[j]); },
      [&](std::size_t i) { return fixed_start ? std::hypot(px[i] - sx, py[i] - sy) : 0.0; });
  WIPER_ASSERT(status == wiper::Status::ok);
}

}  // namespace

int main() {
  std::mt19937 random(2024);
  const auto costs = std::make_unique<wiper::TransitionCosts<double, 64>>();
  const auto exact = std::make_unique<wiper::HeldKarp<double, 16>>();
  const auto astar = std::make_unique<wiper::AStarOrdering<double, 64, 4096>>();
  double gap_sum = 0.0;
  double worst = 0.0;
  for (int trial = 0; trial < 100; ++trial) {
    const std::size_t n = 4 + static_cast<std::size_t>(trial) % 13;
    random_costs(*costs, n, random, trial % 3 != 0);
    wiper::Ordering<64> best;
    wiper::Ordering<64> planned;
    if (exact->solve(*costs, best) != wiper::Status::ok ||
        wiper::order_copies(*costs, 0.05, *astar, planned) != wiper::Status::ok) {
      return 1;
    }
    const double gap = planned.length / best.length - 1.0;
    gap_sum += gap;
    worst = std::fmax(worst, gap);
  }
  std::printf("ordering vs Held-Karp, 100 instances N = 4..16: mean gap %.3f %%, worst %.3f %%\n",
              100.0 * gap_sum / 100.0, 100.0 * worst);
  double total_ms = 0.0;
  for (int trial = 0; trial < 10; ++trial) {
    random_costs(*costs, 64, random, true);
    wiper::Ordering<64> planned;
    const auto start = std::chrono::steady_clock::now();
    if (wiper::order_copies(*costs, 0.05, *astar, planned) != wiper::Status::ok) {
      return 1;
    }
    total_ms +=
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  }
  std::printf("ordering N = 64: %.1f ms (mean of 10)\n", total_ms / 10.0);
  return 0;
}
