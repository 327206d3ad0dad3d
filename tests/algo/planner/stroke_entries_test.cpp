#include "algo/planner/stroke_entries.hpp"

#include <array>
#include <cmath>
#include <limits>

#include "unit_test.hpp"
#include "xorshift.hpp"

namespace {

#if defined(WIPER_TARGET_TESTS)
constexpr std::size_t kMaxExactCopies = 5;  // the oracle's table: 2^5·5·8 doubles on target
constexpr std::size_t kPhases = 4;
constexpr int kInstances = 12;
constexpr double kWorstGap = 0.10;  // measured 8.1 % (one instance of 12 at 4 phases)
#else
constexpr std::size_t kMaxExactCopies = 7;  // 2^7·7·12 doubles: 84 KiB
constexpr std::size_t kPhases = 6;
constexpr int kInstances = 60;
constexpr double kWorstGap = 0.05;  // measured 2.6 %
#endif
constexpr std::size_t kCopies = 8;
constexpr std::size_t kStates = 2 * kPhases;
constexpr double kPi = 3.14159265358979323846;
using Entries = wiper::StrokeEntries<double, kCopies, kPhases>;
using Point = Entries::Point;
using Choice = wiper::EntryChoice;

double euclidean(const Point& a, const Point& b, std::size_t = 0, std::size_t = 0) {
  return (b - a).norm();
}

// The exact optimum over order × entry phase × direction: Held-Karp over (visited copies, last
// copy, its state), written here from the definition of the path's cost.
double exact_cost(const Entries& entries, const wiper::EntryOptions<double>& options) {
  static std::array<double, (std::size_t{1} << kMaxExactCopies) * kMaxExactCopies * kStates> table;
  const std::size_t n = entries.copies();
  const std::size_t states = 2 * entries.phases();
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  auto at = [&](std::size_t mask, std::size_t j, std::size_t s) -> double& {
    return table[(mask * kMaxExactCopies + j) * kStates + s];
  };
  table.fill(kInfinity);
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t s = 0; s < states; ++s) {
      if (entries.enterable(j, s / 2)) {
        at(std::size_t{1} << j, j, s) =
            entries.start_cost(j, Entries::state(s), euclidean, options);
      }
    }
  }
  const std::size_t full = (std::size_t{1} << n) - 1;
  for (std::size_t mask = 1; mask <= full; ++mask) {
    for (std::size_t j = 0; j < n; ++j) {
      for (std::size_t s = 0; s < states; ++s) {
        const double here = at(mask, j, s);
        if (here == kInfinity) {
          continue;
        }
        for (std::size_t k = 0; k < n; ++k) {
          if ((mask >> k & 1u) != 0) {
            continue;
          }
          for (std::size_t t = 0; t < states; ++t) {
            if (!entries.enterable(k, t / 2)) {
              continue;
            }
            const Choice from = Entries::state(s);
            const Choice to = Entries::state(t);
            const double c =
                here + entries.transition(j, from, k, to,
                                          euclidean(entries.point(j, from), entries.point(k, to)),
                                          options);
            double& next = at(mask | std::size_t{1} << k, k, t);
            next = c < next ? c : next;
          }
        }
      }
    }
  }
  double best = kInfinity;
  for (std::size_t j = 0; j < n; ++j) {
    for (std::size_t s = 0; s < states; ++s) {
      if (at(full, j, s) < kInfinity) {
        const double c =
            at(full, j, s) + entries.end_cost(j, Entries::state(s), euclidean, options);
        best = c < best ? c : best;
      }
    }
  }
  return best;
}

// An elongated loop (an ellipse 8 × 4 cm through its anchor), copies at random places and
// rotations on a 0.6 × 0.4 m table; some entries barred as a keep-out would bar them.
void random_instance(wiper::test::Xorshift32& noise, std::size_t n, Entries& entries,
                     wiper::EntryOptions<double>& options) {
  std::array<Point, kPhases> samples{};
  for (std::size_t k = 0; k < kPhases; ++k) {
    const double phi = 2.0 * kPi * static_cast<double>(k) / kPhases;
    double sine = 0.0;
    double cosine = 0.0;
    wiper::sin_cos(phi, sine, cosine);  // libm-free: the same instances on host and target
    samples[k] = Point(0.04 * cosine - 0.04, 0.02 * sine);
  }
  CHECK_EQUAL(wiper::Status::ok, entries.set_stroke(samples));
  for (std::size_t i = 0; i < n; ++i) {
    // One draw per statement: the order of a call's arguments is the compiler's, and the
    // instances must be the same on host and target.
    const double x = 0.6 * noise.unit();
    const double y = 0.4 * noise.unit();
    const double barred = 0.2 * noise.unit();  // a few percent of the entries barred
    const double rotation = 2.0 * kPi * noise.unit();
    const double scale = 0.9 + 0.4 * noise.unit();
    CHECK_EQUAL(wiper::Status::ok,
                entries.add_copy(Point(x, y), rotation, scale,
                                 [&](const Point& p) { return p.x() > barred; }));
  }
  options.has_start = noise.unit() < 0.7;
  options.start.x() = 0.6 * noise.unit();
  options.start.y() = 0.4 * noise.unit();
  options.has_end = noise.unit() < 0.5;
  options.end.x() = 0.6 * noise.unit();
  options.end.y() = 0.4 * noise.unit();
}

// The planner's way: the anchors ordered (A* and its polish), then entries and order together.
// (The cost comes back by reference: the target harness's checks return from a void function.)
void heuristic_cost(Entries& entries, const wiper::EntryOptions<double>& options,
                    std::array<Choice, kCopies>& choices, double& phase_zero_cost, double& cost) {
  static wiper::TransitionCosts<double, kCopies> costs;
  static wiper::AStarOrdering<double, kCopies, 512> astar;
  const std::size_t n = entries.copies();
  auto anchor = [&](std::size_t i) { return entries.point(i, 0); };
  CHECK_EQUAL(wiper::Status::ok,
              costs.assign(
                  n, [&](std::size_t i, std::size_t j) { return euclidean(anchor(i), anchor(j)); },
                  [&](std::size_t j) {
                    return options.has_start ? euclidean(options.start, anchor(j)) : 0.0;
                  },
                  [&](std::size_t i) {
                    return options.has_end ? euclidean(anchor(i), options.end) : 0.0;
                  }));
  wiper::Ordering<kCopies> ordering;
  CHECK_EQUAL(wiper::Status::ok, wiper::order_copies(costs, 0.0, astar, ordering));
  choices.fill(Choice{});
  phase_zero_cost =
      entries.path_cost(ordering.order.span(), std::span(choices.data(), n), euclidean, options);
  cost = wiper::order_and_enter(entries, euclidean, options, costs, astar, ordering,
                                std::span(choices.data(), n));
  // The cost returned is the cost of the path returned, every copy once.
  DOUBLES_EQUAL(
      cost,
      entries.path_cost(ordering.order.span(), std::span(choices.data(), n), euclidean, options),
      1e-12);
  std::array<bool, kCopies> seen{};
  for (std::uint16_t i : ordering.order) {
    CHECK(!seen[i]);
    seen[i] = true;
    CHECK(entries.enterable(i, choices[i].phase));
  }
  UNSIGNED_LONGS_EQUAL(n, ordering.order.size());
}

}  // namespace

TEST_GROUP(StrokeEntries){};

TEST(StrokeEntries, TheEntryPointIsTheStrokesPointUnderHAndItsTangentTurnsWithIt) {
  static Entries entries;
  const std::array<Point, 4> square{{Point(0, 0), Point(0.1, 0), Point(0.1, 0.1), Point(0, 0.1)}};
  CHECK_EQUAL(wiper::Status::ok, entries.set_stroke(square));
  CHECK_EQUAL(wiper::Status::ok,
              entries.add_copy(Point(1.0, 2.0), kPi / 2, 2.0, [](const Point&) { return false; }));
  // Rotated a quarter turn and doubled: (0.1, 0) → (0, 0.2) from the anchor.
  CHECK((entries.point(0, 1) - Point(1.0, 2.2)).norm() < 1e-12);
  // At phase 1 the stroke runs from (0, 0) to (0.1, 0.1): direction (1, 1)/√2, turned to (−1, 1).
  CHECK((entries.tangent(0, 1, false) - Point(-1.0, 1.0) / std::sqrt(2.0)).norm() < 1e-12);
  CHECK((entries.tangent(0, 1, true) + Point(-1.0, 1.0) / std::sqrt(2.0)).norm() < 1e-12);
  CHECK(entries.enterable(0, 0));  // the anchor always
  CHECK(!entries.enterable(0, 1));
  // The turn cost: copy 1's anchor lies 1 m straight down (d = −y); at phase 0 both copies
  // run along (1, −1)/√2 turned a quarter: (1, 1)/√2, so d·t = −1/√2 leaving and entering.
  wiper::EntryOptions<double> options;
  const double l = 1.0;
  CHECK_EQUAL(wiper::Status::ok,
              entries.add_copy(Point(1.0, 1.0), kPi / 2, 2.0, [](const Point&) { return true; }));
  const double k = options.turn_cost_m;
  const double c = 1.0 / std::sqrt(2.0);
  const Choice forward{0, false};
  const Choice reversed{0, true};
  DOUBLES_EQUAL(l + 2 * k * (1 + c), entries.transition(0, forward, 1, forward, l, options), 1e-12);
  DOUBLES_EQUAL(l + 2 * k * (1 - c), entries.transition(0, reversed, 1, reversed, l, options),
                1e-12);
  DOUBLES_EQUAL(l + 2 * k, entries.transition(0, forward, 1, reversed, l, options), 1e-12);
}

TEST(StrokeEntries, RefusesBadStrokesAndCopies) {
  static Entries entries;
  const std::array<Point, 2> off_anchor{{Point(0.01, 0), Point(0.1, 0)}};
  const std::array<Point, 2> nan{{Point(0, 0), Point(NAN, 0)}};
  std::array<Point, kPhases + 1> too_many{};
  CHECK_EQUAL(wiper::Status::empty_input, entries.set_stroke({}));
  CHECK_EQUAL(wiper::Status::out_of_range, entries.set_stroke(off_anchor));
  CHECK_EQUAL(wiper::Status::non_finite_input, entries.set_stroke(nan));
  CHECK_EQUAL(wiper::Status::over_capacity, entries.set_stroke(too_many));
  CHECK_EQUAL(wiper::Status::invalid_state,
              entries.add_copy(Point(0, 0), 0.0, 1.0, [](const Point&) { return true; }));
  const std::array<Point, 1> point{{Point(0, 0)}};
  CHECK_EQUAL(wiper::Status::ok, entries.set_stroke(point));
  CHECK_EQUAL(wiper::Status::non_finite_input,
              entries.add_copy(Point(0, INFINITY), 0.0, 1.0, [](const Point&) { return true; }));
  CHECK_EQUAL(0u, entries.copies());
}

TEST(StrokeEntries, TheExactChoiceForAnOrderMatchesEveryAssignment) {
  // For a fixed order the dynamic programme is exact: brute force over (2K)^n assignments.
  wiper::test::Xorshift32 noise{77u};
  static Entries entries;
  for (int trial = 0; trial < 6; ++trial) {
    const std::size_t n = 3;
    wiper::EntryOptions<double> options;
    random_instance(noise, n, entries, options);
    const std::array<std::uint16_t, 3> order{{2, 0, 1}};
    std::array<Choice, kCopies> choices{};
    const double chosen = entries.choose(order, euclidean, options, std::span(choices.data(), n));
    double best = std::numeric_limits<double>::infinity();
    std::array<Choice, kCopies> all{};
    for (std::size_t code = 0; code < kStates * kStates * kStates; ++code) {
      bool allowed = true;
      for (std::size_t i = 0, c = code; i < n; ++i, c /= kStates) {
        all[i] = Entries::state(c % kStates);
        allowed = allowed && entries.enterable(i, all[i].phase);
      }
      if (allowed) {
        best =
            std::fmin(best, entries.path_cost(order, std::span(all.data(), n), euclidean, options));
      }
    }
    DOUBLES_EQUAL(best, chosen, 1e-12);
    DOUBLES_EQUAL(
        chosen, entries.path_cost(order, std::span(choices.data(), n), euclidean, options), 1e-12);
  }
}

TEST(StrokeEntries, OrderAndEntriesTogetherAreNearTheExactOptimumAndShorterThanPhaseZero) {
  wiper::test::Xorshift32 noise{9001u};
  static Entries entries;
  double gap_sum = 0.0;
  double worst_gap = 0.0;
  double saving_sum = 0.0;
  for (int trial = 0; trial < kInstances; ++trial) {
    const std::size_t n = 3 + static_cast<std::size_t>(trial) % (kMaxExactCopies - 2);
    wiper::EntryOptions<double> options;
    random_instance(noise, n, entries, options);
    std::array<Choice, kCopies> choices{};
    double phase_zero = 0.0;
    double heuristic = 0.0;
    heuristic_cost(entries, options, choices, phase_zero, heuristic);
    const double exact = exact_cost(entries, options);
    CHECK(heuristic >= exact - 1e-12);       // the oracle is exact
    CHECK(heuristic <= phase_zero + 1e-12);  // entries never make it worse
    const double gap = heuristic / exact - 1.0;
    gap_sum += gap;
    worst_gap = std::fmax(worst_gap, gap);
    saving_sum += 1.0 - heuristic / phase_zero;
  }
  // Host: mean 0.18 %, a sixth of the path and its turns saved (K = 6, 3-7 copies).
  CHECK(gap_sum / kInstances <= 0.01);
  CHECK(worst_gap <= kWorstGap);
  CHECK(saving_sum / kInstances >= 0.10);
}
