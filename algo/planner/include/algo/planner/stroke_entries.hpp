#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "algo/core/point2.hpp"
#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"
#include "algo/planner/ordering.hpp"

namespace wiper {

/// Where each copy's stroke is entered and which way it runs: the paper leaves "start/end
/// points and directions" of the copies open (§V). A stroke is closed (one period returns to
/// its start), so a copy entered at phase φ is left at the same point: the transitions run
/// between entry points, and the ordering becomes a generalised travelling-salesman path over
/// (copy, entry phase, direction).
///
/// A transition's cost is its length plus a turn cost: κ·(1 − cos) of the angle between the
/// stroke's velocity where the tool leaves a copy and the transition's direction, and again
/// between the transition's direction and the next stroke's velocity where it enters (the
/// filter of Eqs. (8)-(9) carries the set-point over with the stroke's velocity; a tool that
/// must turn round on arrival or departure brakes and drags). Reversing a stroke changes no
/// length (the same points), only these turns. The cost is symmetric under running the whole
/// path backwards with every direction flipped.
template <typename Scalar>
struct EntryOptions {
  Scalar turn_cost_m = Scalar(0.01);  ///< κ: a right-angle turn costs as much as 1 cm of path
  bool has_start = false;             ///< the tool's position before the first copy
  Point2<Scalar> start{Scalar(0), Scalar(0)};
  bool has_end = false;  ///< where the tool goes after the last copy
  Point2<Scalar> end{Scalar(0), Scalar(0)};
};

/// The copy index a length function gets for the start or the end point (not a copy).
inline constexpr std::size_t kNotACopy = static_cast<std::size_t>(-1);

/// One copy's choice: its entry phase k/K and direction.
struct EntryChoice {
  std::uint8_t phase = 0;
  bool reversed = false;
};

/// The candidate entries of every copy (K phases × 2 directions) and the exact choice for a
/// given order by dynamic programming over consecutive copies, O(n·(2K)²). Points and tangents
/// are computed from each copy's H (Eq. (7)) and the stroke's path at K phases, so the memory
/// is O(copies + K). Allocation-free.
template <typename Scalar, std::size_t MaxCopies, std::size_t MaxPhases>
class StrokeEntries {
  static_assert(MaxPhases >= 1 && MaxPhases <= 32, "entry phases are one bit each in a mask");
  static constexpr std::size_t kStates = 2 * MaxPhases;

 public:
  using Point = Point2<Scalar>;

  /// The stroke's path at K = samples.size() phases k/K (stroke coordinates relative to its
  /// anchor: sample 0 is the anchor itself). Clears the copies. empty_input for none,
  /// over_capacity beyond MaxPhases, non_finite_input for NaN/Inf, out_of_range if sample 0 is
  /// not the anchor.
  Status set_stroke(std::span<const Point> samples) {
    if (samples.empty()) {
      return Status::empty_input;
    }
    if (samples.size() > MaxPhases) {
      return Status::over_capacity;
    }
    for (const Point& p : samples) {
      if (!is_finite(p.x()) || !is_finite(p.y())) {
        return Status::non_finite_input;
      }
    }
    if (samples[0].squaredNorm() > Scalar(1e-12)) {
      return Status::out_of_range;
    }
    const std::size_t k_count = samples.size();
    for (std::size_t k = 0; k < k_count; ++k) {
      samples_[k] = samples[k];
      // The stroke's direction at phase k/K, from its neighbours (the path is periodic).
      const Point along = samples[(k + 1) % k_count] - samples[(k + k_count - 1) % k_count];
      const Scalar length = along.norm();
      tangents_[k] = length > Scalar(0) ? Point(along / length) : Point(Scalar(0), Scalar(0));
    }
    phases_ = k_count;
    copies_.clear();
    return Status::ok;
  }

  /// Adds the next copy, placed by H (anchor, rotation, scale). `enterable(point)` says where a
  /// transition may end (a keep-out's clearance); phase 0, the anchor, always may.
  /// over_capacity beyond MaxCopies; invalid_state before set_stroke(); non_finite_input.
  template <typename Enterable>
  Status add_copy(const Point& anchor, Scalar rotation_rad, Scalar scale, Enterable enterable) {
    if (phases_ == 0) {
      return Status::invalid_state;
    }
    if (!is_finite(anchor.x()) || !is_finite(anchor.y()) || !is_finite(rotation_rad) ||
        !is_finite(scale)) {
      return Status::non_finite_input;
    }
    double sine = 0.0;
    double cosine = 0.0;
    sin_cos(static_cast<double>(rotation_rad), sine, cosine);  // libm-free: the same on the board
    const auto c = static_cast<Scalar>(cosine);
    const auto si = static_cast<Scalar>(sine);
    const Placed placed{anchor, scale * c, scale * si, c, si, 1u};
    WIPER_TRY(copies_.push_back(placed));
    for (std::size_t k = 1; k < phases_; ++k) {
      if (enterable(point(copies_.size() - 1, k))) {
        copies_.back().enterable |= std::uint32_t{1} << k;
      }
    }
    return Status::ok;
  }

  std::size_t copies() const { return copies_.size(); }
  std::size_t phases() const { return phases_; }
  bool enterable(std::size_t copy, std::size_t phase) const {
    return (copies_[copy].enterable >> phase & 1u) != 0;
  }

  /// Where copy `copy` is entered (and left) at phase k/K.
  Point point(std::size_t copy, std::size_t phase) const {
    const Placed& c = copies_[copy];
    const Point& p = samples_[phase];
    return c.anchor + Point(c.a * p.x() - c.b * p.y(), c.b * p.x() + c.a * p.y());
  }
  /// The stroke's unit direction there (flipped when reversed).
  Point tangent(std::size_t copy, std::size_t phase, bool reversed) const {
    const Placed& c = copies_[copy];
    const Point& t = tangents_[phase];
    const Point turned(c.cosine * t.x() - c.sine * t.y(), c.sine * t.x() + c.cosine * t.y());
    return reversed ? Point(-turned) : turned;
  }
  Point point(std::size_t copy, const EntryChoice& c) const { return point(copy, c.phase); }

  /// The cost of the transition from copy i left as `from` to copy j entered as `to`, its
  /// length given.
  Scalar transition(std::size_t i, const EntryChoice& from, std::size_t j, const EntryChoice& to,
                    Scalar length, const EntryOptions<Scalar>& options) const {
    const Point d = point(j, to.phase) - point(i, from.phase);
    return length + turn(tangent(i, from.phase, from.reversed), d, options) +
           turn(d, tangent(j, to.phase, to.reversed), options);
  }

  /// The cost of a whole path: `order` with `choices` (indexed by copy), lengths from
  /// `length(a, b, i, j)` (points a of copy i and b of copy j; kNotACopy for the start or the
  /// end), the start and end edges if the options have them.
  template <typename LengthFunction>
  Scalar path_cost(std::span<const std::uint16_t> order, std::span<const EntryChoice> choices,
                   LengthFunction length, const EntryOptions<Scalar>& options) const {
    Scalar total = Scalar(0);
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t j = order[k];
      if (k == 0) {
        total += start_cost(j, choices[j], length, options);
      } else {
        const std::size_t i = order[k - 1];
        total += transition(i, choices[i], j, choices[j],
                            length(point(i, choices[i]), point(j, choices[j]), i, j), options);
      }
    }
    return order.empty() ? total
                         : total + end_cost(order.back(), choices[order.back()], length, options);
  }

  /// The start's edge into copy j entered as `to` (0 without a start).
  template <typename LengthFunction>
  Scalar start_cost(std::size_t j, const EntryChoice& to, LengthFunction length,
                    const EntryOptions<Scalar>& options) const {
    return options.has_start ? outside_edge(j, to, options.start, true, length, options)
                             : Scalar(0);
  }
  /// The end's edge out of copy i left as `from` (0 without an end).
  template <typename LengthFunction>
  Scalar end_cost(std::size_t i, const EntryChoice& from, LengthFunction length,
                  const EntryOptions<Scalar>& options) const {
    return options.has_end ? outside_edge(i, from, options.end, false, length, options) : Scalar(0);
  }

  /// The best entry of every copy for `order` (a permutation of the copies), exactly, by
  /// dynamic programming: `choices[copy]` gets it, the return value its path cost.
  /// length(a, b, i, j) gives a transition's length (see path_cost()). Lengths are evaluated once
  /// per pair of phases of consecutive copies: n·K² calls.
  template <typename LengthFunction>
  Scalar choose(std::span<const std::uint16_t> order, LengthFunction length,
                const EntryOptions<Scalar>& options, std::span<EntryChoice> choices) {
    constexpr Scalar kInfinity = std::numeric_limits<Scalar>::max();
    const std::size_t states = 2 * phases_;
    std::array<Scalar, kStates> here{};
    std::array<Scalar, kStates> next{};
    for (std::size_t s = 0; s < states; ++s) {
      here[s] =
          enterable(order[0], s / 2) ? start_cost(order[0], state(s), length, options) : kInfinity;
    }
    for (std::size_t k = 1; k < order.size(); ++k) {
      const std::size_t i = order[k - 1];
      const std::size_t j = order[k];
      next.fill(kInfinity);
      for (std::size_t pi = 0; pi < phases_; ++pi) {
        if (!enterable(i, pi)) {
          continue;
        }
        for (std::size_t pj = 0; pj < phases_; ++pj) {
          if (!enterable(j, pj)) {
            continue;
          }
          const Scalar l = length(point(i, pi), point(j, pj), i, j);
          for (std::size_t si = 2 * pi; si < 2 * pi + 2; ++si) {
            if (here[si] == kInfinity) {
              continue;
            }
            for (std::size_t sj = 2 * pj; sj < 2 * pj + 2; ++sj) {
              const Scalar c = here[si] + transition(i, state(si), j, state(sj), l, options);
              if (c < next[sj]) {
                next[sj] = c;
                back_[k * kStates + sj] = static_cast<std::uint8_t>(si);
              }
            }
          }
        }
      }
      here = next;
    }
    std::size_t best = 0;
    Scalar best_cost = kInfinity;
    for (std::size_t s = 0; s < states; ++s) {
      if (here[s] == kInfinity) {
        continue;
      }
      const Scalar c = here[s] + end_cost(order.back(), state(s), length, options);
      if (c < best_cost) {
        best_cost = c;
        best = s;
      }
    }
    for (std::size_t k = order.size(); k-- > 0;) {
      choices[order[k]] = state(best);
      best = k > 0 ? back_[k * kStates + best] : best;
    }
    return best_cost;
  }

  /// A state's choice: phase s/2, reversed for odd s.
  static EntryChoice state(std::size_t s) {
    return {static_cast<std::uint8_t>(s / 2), (s & 1u) != 0};
  }

 private:
  struct Placed {
    Point anchor;
    Scalar a;  // scale·cos, scale·sin of the copy's rotation
    Scalar b;
    Scalar cosine;
    Scalar sine;
    std::uint32_t enterable;  // bit k: phase k may be entered
  };

  // The edge between copy j (as `c`) and a point that is no copy: into the copy from it (the
  // start) or out of the copy to it (the end).
  template <typename LengthFunction>
  Scalar outside_edge(std::size_t j, const EntryChoice& c, const Point& outside, bool into_copy,
                      LengthFunction length, const EntryOptions<Scalar>& options) const {
    const Point p = point(j, c.phase);
    const Point t = tangent(j, c.phase, c.reversed);
    return into_copy ? length(outside, p, kNotACopy, j) + turn(p - outside, t, options)
                     : length(p, outside, j, kNotACopy) + turn(t, outside - p, options);
  }

  static Scalar turn(const Point& from, const Point& to, const EntryOptions<Scalar>& options) {
    const Scalar norms = from.norm() * to.norm();
    if (!(norms > Scalar(0))) {
      return Scalar(0);  // no transition (or a stroke standing still): no turn
    }
    return options.turn_cost_m * (Scalar(1) - from.dot(to) / norms);
  }

  std::array<Point, MaxPhases> samples_{};
  std::array<Point, MaxPhases> tangents_{};
  std::size_t phases_ = 0;
  StaticVector<Placed, MaxCopies> copies_;
  std::array<std::uint8_t, MaxCopies * kStates> back_{};
};

/// Order and entries together: from an order (the ordering of anchors), alternately the exact
/// entries for the order (StrokeEntries::choose) and the order polished for those entry points
/// (improve_order on their lengths), while the path's cost falls; at most `rounds` rounds.
/// `costs` is scratch. Returns the cost of `ordering` with `choices`.
template <typename Scalar, std::size_t MaxCopies, std::size_t MaxPhases, typename LengthFunction>
Scalar order_with_entries(StrokeEntries<Scalar, MaxCopies, MaxPhases>& entries,
                          LengthFunction length, const EntryOptions<Scalar>& options,
                          TransitionCosts<Scalar, MaxCopies>& costs, Ordering<MaxCopies>& ordering,
                          std::span<EntryChoice> choices, int rounds = 8) {
  Scalar cost = entries.choose(ordering.order.span(), length, options, choices);
  std::array<EntryChoice, MaxCopies> trial{};
  const std::size_t n = entries.copies();
  for (int round = 0; round < rounds && n > 1; ++round) {
    const Status assigned = costs.assign(
        n,
        [&](std::size_t i, std::size_t j) {
          if (j < i) {
            return costs.distance(j, i);  // row j is filled: one route per pair, symmetric
          }
          return length(entries.point(i, choices[i]), entries.point(j, choices[j]), i, j);
        },
        [&](std::size_t j) {
          return options.has_start
                     ? length(options.start, entries.point(j, choices[j]), kNotACopy, j)
                     : Scalar(0);
        },
        [&](std::size_t i) {
          return options.has_end ? length(entries.point(i, choices[i]), options.end, i, kNotACopy)
                                 : Scalar(0);
        });
    if (assigned != Status::ok) {
      break;
    }
    Ordering<MaxCopies> candidate = ordering;
    improve_order(costs, candidate);
    const Scalar trial_cost =
        entries.choose(candidate.order.span(), length, options, std::span(trial.data(), n));
    if (!(trial_cost < cost * (Scalar(1) - Scalar(1e-9)))) {
      break;
    }
    cost = trial_cost;
    ordering.order = candidate.order;
    for (std::size_t i = 0; i < n; ++i) {
      choices[i] = trial[i];
    }
  }
  return cost;
}

/// The planner's search over order × entry × direction: two starts, the cheaper kept. One from
/// `ordering` as given (the order of the anchors, over `costs`: anchor to anchor); one from an
/// order of the nearest entries, over distances min over entry pairs of |P(i, a) − P(j, b)|
/// plus the detour the anchors' route took (costs(i, j) − |A_i − A_j|, the keep-outs' share),
/// and from the start / to the end the nearest entry.
/// Each is refined by order_with_entries. `costs` holds the anchors' costs on entry and is
/// scratch after. Returns the cost of `ordering` with `choices`.
template <typename Scalar, std::size_t MaxCopies, std::size_t MaxPhases, std::size_t OpenCapacity,
          typename LengthFunction>
Scalar order_and_enter(StrokeEntries<Scalar, MaxCopies, MaxPhases>& entries, LengthFunction length,
                       const EntryOptions<Scalar>& options,
                       TransitionCosts<Scalar, MaxCopies>& costs,
                       AStarOrdering<Scalar, MaxCopies, OpenCapacity>& astar,
                       Ordering<MaxCopies>& ordering, std::span<EntryChoice> choices) {
  const std::size_t n = entries.copies();
  const std::size_t phases = entries.phases();
  // The second start's distances first, while `costs` still holds the anchors'.
  auto nearest = [&](std::size_t i, std::size_t j) {
    Scalar best = std::numeric_limits<Scalar>::max();
    for (std::size_t a = 0; a < phases; ++a) {
      for (std::size_t b = 0; b < phases; ++b) {
        if (entries.enterable(i, a) && entries.enterable(j, b)) {
          const Scalar d = (entries.point(j, b) - entries.point(i, a)).norm();
          best = d < best ? d : best;
        }
      }
    }
    return best;
  };
  auto nearest_to = [&](const Point2<Scalar>& p, std::size_t j) {
    Scalar best = std::numeric_limits<Scalar>::max();
    for (std::size_t b = 0; b < phases; ++b) {
      const Scalar d = (entries.point(j, b) - p).norm();
      best = entries.enterable(j, b) && d < best ? d : best;
    }
    return best;
  };
  Ordering<MaxCopies> second;
  const Status updated = costs.update(
      [&](std::size_t i, std::size_t j, Scalar anchors) {
        const Scalar detour = anchors - (entries.point(j, 0) - entries.point(i, 0)).norm();
        return nearest(i, j) + (detour > Scalar(0) ? detour : Scalar(0));
      },
      [&](std::size_t j) { return options.has_start ? nearest_to(options.start, j) : Scalar(0); },
      [&](std::size_t i) { return options.has_end ? nearest_to(options.end, i) : Scalar(0); });
  const bool has_second =
      updated == Status::ok && order_copies(costs, Scalar(0), astar, second) == Status::ok;
  Scalar cost = order_with_entries(entries, length, options, costs, ordering, choices);
  if (has_second) {
    std::array<EntryChoice, MaxCopies> other{};
    const Scalar other_cost =
        order_with_entries(entries, length, options, costs, second, std::span(other.data(), n));
    if (other_cost < cost) {
      cost = other_cost;
      ordering.order = second.order;
      for (std::size_t i = 0; i < n; ++i) {
        choices[i] = other[i];
      }
    }
  }
  return cost;
}

}  // namespace wiper
