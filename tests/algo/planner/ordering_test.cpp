#include "algo/planner/ordering.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

#if defined(WIPER_TARGET_TESTS)
constexpr std::size_t kExactMax = 10;  // the Held-Karp table: 2^10·10 doubles (80 KiB) on target
constexpr std::size_t kOpenCapacity = 1024;
#else
constexpr std::size_t kExactMax = 16;  // 2^16·16 doubles: 8 MiB, host only
constexpr std::size_t kOpenCapacity = 2048;
#endif
constexpr std::size_t kNodes = 16;
using Costs = wiper::TransitionCosts<double, kNodes>;
using Order = wiper::Ordering<kNodes>;

Costs g_costs;
wiper::HeldKarp<double, kExactMax> g_exact;
wiper::AStarOrdering<double, kNodes, kOpenCapacity> g_astar;
std::array<double, kNodes> g_x;
std::array<double, kNodes> g_y;

void random_instance(wiper::test::Xorshift32& noise, std::size_t n, bool fixed_start,
                     bool fixed_end = false) {
  for (std::size_t i = 0; i < n; ++i) {
    g_x[i] = 1.2 * noise.unit();
    g_y[i] = 0.8 * noise.unit();
  }
  const double sx = 1.2 * noise.unit();
  const double sy = 0.8 * noise.unit();
  const double ex = fixed_end ? 1.2 * noise.unit() : 0.0;
  const double ey = fixed_end ? 0.8 * noise.unit() : 0.0;
  const wiper::Status status = g_costs.assign(
      n, [](std::size_t i, std::size_t j) { return std::hypot(g_x[i] - g_x[j], g_y[i] - g_y[j]); },
      [&](std::size_t i) { return fixed_start ? std::hypot(g_x[i] - sx, g_y[i] - sy) : 0.0; },
      [&](std::size_t i) { return fixed_end ? std::hypot(g_x[i] - ex, g_y[i] - ey) : 0.0; });
  WIPER_ASSERT(status == wiper::Status::ok);
}

}  // namespace

TEST_GROUP(Ordering){};

TEST(Ordering, HeldKarpMatchesBruteForceOnSmallInstances) {
  wiper::test::Xorshift32 noise{4242u};
  for (int trial = 0; trial < 20; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial % 5);  // 3..7: 5040 orders at most
    random_instance(noise, n, trial % 2 == 0, trial % 3 == 0);      // a fixed end on every third
    Order exact;
    CHECK_EQUAL(wiper::Status::ok, g_exact.solve(g_costs, exact));
    UNSIGNED_LONGS_EQUAL(n, exact.order.size());
    std::array<std::uint16_t, 8> permutation{};
    for (std::size_t i = 0; i < n; ++i) {
      permutation[i] = static_cast<std::uint16_t>(i);
    }
    double best = std::numeric_limits<double>::max();
    do {
      best = std::fmin(best,
                       g_costs.path_length(std::span<const std::uint16_t>(permutation.data(), n)));
    } while (
        std::next_permutation(permutation.begin(), permutation.begin() + static_cast<long>(n)));
    DOUBLES_EQUAL(best, exact.length, 1e-12);
  }
}

TEST(Ordering, ThePlannersOrderingIsNeverBelowAndOnAverageWithinOnePercentOfExact) {
  wiper::test::Xorshift32 noise{2718u};
  double gap_sum = 0.0;
  double worst_gap = 0.0;
  const int instances = 100;
  for (int trial = 0; trial < instances; ++trial) {
    const std::size_t n = 4 + static_cast<std::size_t>(trial) % (kExactMax - 3);
    random_instance(noise, n, trial % 3 != 0, trial % 4 == 1);
    Order exact;
    CHECK_EQUAL(wiper::Status::ok, g_exact.solve(g_costs, exact));
    Order heuristic;
    CHECK_EQUAL(wiper::Status::ok, wiper::order_copies(g_costs, 0.05, g_astar, heuristic));
    UNSIGNED_LONGS_EQUAL(n, heuristic.order.size());
    CHECK(heuristic.length >= exact.length - 1e-9);  // exact is exact
    const double gap = heuristic.length / exact.length - 1.0;
    gap_sum += gap;
    worst_gap = std::fmax(worst_gap, gap);
  }
  DOUBLES_EQUAL(0.0, gap_sum / instances, 0.01);  // mean gap <= 1 %
  DOUBLES_EQUAL(0.0, worst_gap, 0.03);            // worst <= 3 %
}

TEST(Ordering, AStarWithAnAdmissibleGammaIsExact) {
  wiper::test::Xorshift32 noise{99u};
  random_instance(noise, 5, true);  // h = 0 explores partial paths broadly: keep it small
  Order exact;
  CHECK_EQUAL(wiper::Status::ok, g_exact.solve(g_costs, exact));
  Order astar;
  CHECK_EQUAL(wiper::Status::ok, g_astar.solve(g_costs, 0.0, astar));  // h = 0: Dijkstra
  CHECK_FALSE(astar.open_set_full);
  DOUBLES_EQUAL(exact.length, astar.length, 1e-12);
}

TEST(Ordering, AFullOpenSetIsReportedAndStillGivesAValidOrder) {
  wiper::test::Xorshift32 noise{7u};
  random_instance(noise, 16, false);
  static wiper::AStarOrdering<double, kNodes, 64> small;
  Order order;
  CHECK_EQUAL(wiper::Status::ok, small.solve(g_costs, 0.0, order));
  CHECK(order.open_set_full);
  UNSIGNED_LONGS_EQUAL(16, order.order.size());
  std::array<bool, 16> seen{};
  for (const std::uint16_t k : order.order) {
    CHECK_FALSE(seen[k]);
    seen[k] = true;
  }
}

TEST(Ordering, RefusesBadCosts) {
  CHECK_EQUAL(wiper::Status::empty_input, g_costs.assign(
                                              0, [](std::size_t, std::size_t) { return 1.0; },
                                              [](std::size_t) { return 0.0; }));
  CHECK_EQUAL(wiper::Status::over_capacity, g_costs.assign(
                                                17, [](std::size_t, std::size_t) { return 1.0; },
                                                [](std::size_t) { return 0.0; }));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              g_costs.assign(
                  3, [](std::size_t, std::size_t) { return std::nan(""); },
                  [](std::size_t) { return 0.0; }));
  CHECK_EQUAL(wiper::Status::out_of_range, g_costs.assign(
                                               3, [](std::size_t, std::size_t) { return 1.0; },
                                               [](std::size_t) { return -1.0; }));
  Order order;
  CHECK_EQUAL(wiper::Status::ok, g_costs.assign(
                                     3, [](std::size_t, std::size_t) { return 1.0; },
                                     [](std::size_t) { return 0.0; }));
  CHECK_EQUAL(wiper::Status::out_of_range, g_astar.solve(g_costs, -1.0, order));
}
