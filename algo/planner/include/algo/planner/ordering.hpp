#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "algo/core/result.hpp"
#include "algo/core/scalar_math.hpp"
#include "algo/core/static_vector.hpp"

namespace wiper {

/// The costs an ordering minimises: an open path over N copies, optionally from a fixed start
/// and to a fixed end. distance(i, j) is the length of the transition from copy i to copy j
/// (Euclidean between centres, or the length of a route around keep-outs), start(i) from the
/// tool's position to copy i, end(i) from copy i to where the tool goes last (all zero when
/// free). Distances must be symmetric; lengths finite and non-negative.
template <typename Scalar, std::size_t MaxNodes>
class TransitionCosts {
 public:
  /// empty_input for no copies, over_capacity beyond MaxNodes, non_finite_input / out_of_range
  /// for a NaN, infinite or negative length.
  template <typename DistanceFunction, typename StartFunction>
  Status assign(std::size_t nodes, DistanceFunction distance, StartFunction start) {
    return assign(nodes, distance, start, [](std::size_t) { return Scalar(0); });
  }

  template <typename DistanceFunction, typename StartFunction, typename EndFunction>
  Status assign(std::size_t nodes, DistanceFunction distance, StartFunction start,
                EndFunction end) {
    if (nodes == 0) {
      return Status::empty_input;
    }
    if (nodes > MaxNodes) {
      return Status::over_capacity;
    }
    for (std::size_t i = 0; i < nodes; ++i) {
      const Scalar s = start(i);
      const Scalar e = end(i);
      if (!is_finite(s) || !is_finite(e)) {
        return Status::non_finite_input;
      }
      if (s < Scalar(0) || e < Scalar(0)) {
        return Status::out_of_range;
      }
      start_[i] = s;
      end_[i] = e;
      for (std::size_t j = 0; j < nodes; ++j) {
        const Scalar d = i == j ? Scalar(0) : distance(i, j);
        if (!is_finite(d)) {
          return Status::non_finite_input;
        }
        if (d < Scalar(0)) {
          return Status::out_of_range;
        }
        distances_[i * MaxNodes + j] = d;
      }
    }
    nodes_ = nodes;
    return Status::ok;
  }

  /// Every distance replaced by f(i, j, its old value) (for i != j; f gets the old value and
  /// must not read the matrix; f(i, j, ·) must equal f(j, i, ·) on symmetric old values to keep
  /// them symmetric), and start(i) / end(i) by start_f(i) / end_f(i).
  /// non_finite_input / out_of_range as assign(), and then nothing changes.
  template <typename UpdateFunction, typename StartFunction, typename EndFunction>
  Status update(UpdateFunction f, StartFunction start_f, EndFunction end_f) {
    for (std::size_t i = 0; i < nodes_; ++i) {
      next_[i] = start_f(i);
      const Scalar e = end_f(i);
      if (!is_finite(next_[i]) || !is_finite(e)) {
        return Status::non_finite_input;
      }
      if (next_[i] < Scalar(0) || e < Scalar(0)) {
        return Status::out_of_range;
      }
    }
    for (std::size_t pass = 0; pass < 2; ++pass) {  // check everything, then write
      for (std::size_t i = 0; i < nodes_; ++i) {
        for (std::size_t j = 0; j < nodes_; ++j) {
          if (i == j) {
            continue;
          }
          const Scalar d = f(i, j, distances_[i * MaxNodes + j]);
          if (!is_finite(d)) {
            return Status::non_finite_input;
          }
          if (d < Scalar(0)) {
            return Status::out_of_range;
          }
          if (pass == 1) {
            next_[j] = d;
          }
        }
        if (pass == 1) {
          // Row i is written only after its values are computed (f may read them).
          for (std::size_t j = 0; j < nodes_; ++j) {
            distances_[i * MaxNodes + j] = i == j ? Scalar(0) : next_[j];
          }
        }
      }
    }
    for (std::size_t i = 0; i < nodes_; ++i) {
      start_[i] = start_f(i);
      end_[i] = end_f(i);
    }
    return Status::ok;
  }

  std::size_t nodes() const { return nodes_; }
  Scalar distance(std::size_t i, std::size_t j) const { return distances_[i * MaxNodes + j]; }
  Scalar start(std::size_t i) const { return start_[i]; }
  Scalar end(std::size_t i) const { return end_[i]; }

  /// Length of the open path visiting `order` from the start to the end.
  Scalar path_length(std::span<const std::uint16_t> order) const {
    if (order.empty()) {
      return Scalar(0);
    }
    Scalar length = start(order[0]);
    for (std::size_t k = 1; k < order.size(); ++k) {
      length = length + distance(order[k - 1], order[k]);
    }
    return length + end(order.back());
  }

 private:
  std::size_t nodes_ = 0;
  std::array<Scalar, MaxNodes * MaxNodes> distances_{};
  std::array<Scalar, MaxNodes> start_{};
  std::array<Scalar, MaxNodes> end_{};
  std::array<Scalar, MaxNodes> next_{};  // update()'s row
};

/// An order of the copies and what finding it took.
template <std::size_t MaxNodes>
struct Ordering {
  StaticVector<std::uint16_t, MaxNodes> order;
  double length = 0.0;
  std::size_t expansions = 0;  ///< A* nodes expanded
  bool open_set_full = false;  ///< A* ran out of open-set room and finished greedily
};

/// Exact shortest open path by Held-Karp dynamic programming, for N <= MaxNodes (the table has
/// 2^MaxNodes·MaxNodes entries: 4 MiB of float for 16). The oracle the heuristics are tested
/// against. over_capacity beyond MaxNodes.
template <typename Scalar, std::size_t MaxNodes>
class HeldKarp {
  static_assert(MaxNodes >= 1 && MaxNodes <= 20, "Held-Karp is exponential: 20 copies at most");

 public:
  template <std::size_t CostNodes>
  Status solve(const TransitionCosts<Scalar, CostNodes>& costs, Ordering<CostNodes>& out) {
    const std::size_t n = costs.nodes();
    if (n == 0) {
      return Status::empty_input;
    }
    if (n > MaxNodes) {
      return Status::over_capacity;
    }
    const std::size_t full = (std::size_t{1} << n) - 1;
    constexpr Scalar kInfinity = std::numeric_limits<Scalar>::max();
    for (std::size_t mask = 1; mask <= full; ++mask) {
      for (std::size_t j = 0; j < n; ++j) {
        cost(mask, j) = kInfinity;
      }
    }
    for (std::size_t j = 0; j < n; ++j) {
      cost(std::size_t{1} << j, j) = costs.start(j);
    }
    for (std::size_t mask = 1; mask <= full; ++mask) {
      for (std::size_t j = 0; j < n; ++j) {
        const Scalar here = cost(mask, j);
        if ((mask & (std::size_t{1} << j)) == 0 || here == kInfinity) {
          continue;
        }
        for (std::size_t k = 0; k < n; ++k) {
          if ((mask & (std::size_t{1} << k)) != 0) {
            continue;
          }
          Scalar& next = cost(mask | (std::size_t{1} << k), k);
          next = std::min(next, here + costs.distance(j, k));
        }
      }
    }
    // Walk back from the best last copy, its edge to the end included.
    std::size_t end = 0;
    for (std::size_t j = 1; j < n; ++j) {
      end = cost(full, j) + costs.end(j) < cost(full, end) + costs.end(end) ? j : end;
    }
    std::array<std::uint16_t, MaxNodes> reversed{};
    std::size_t mask = full;
    std::size_t current = end;
    for (std::size_t step = 0; step < n; ++step) {
      reversed[step] = static_cast<std::uint16_t>(current);
      const std::size_t previous_mask = mask & ~(std::size_t{1} << current);
      if (previous_mask == 0) {
        break;
      }
      std::size_t best = n;
      for (std::size_t k = 0; k < n; ++k) {
        if ((previous_mask & (std::size_t{1} << k)) != 0 &&
            cost(previous_mask, k) + costs.distance(k, current) <=
                cost(mask, current) * (Scalar(1) + Scalar(1e-6)) + Scalar(1e-9)) {
          if (best == n || cost(previous_mask, k) + costs.distance(k, current) <
                               cost(previous_mask, best) + costs.distance(best, current)) {
            best = k;
          }
        }
      }
      mask = previous_mask;
      current = best;
    }
    out.order.clear();
    for (std::size_t step = n; step-- > 0;) {
      WIPER_TRY(out.order.push_back(reversed[step]));
    }
    out.length = static_cast<double>(costs.path_length(out.order.span()));
    out.expansions = 0;
    out.open_set_full = false;
    return Status::ok;
  }

 private:
  Scalar& cost(std::size_t mask, std::size_t j) { return table_[mask * MaxNodes + j]; }

  std::array<Scalar, (std::size_t{1} << MaxNodes) * MaxNodes> table_{};
};

/// A* over partial paths (the paper's §III-B): a state is the copies visited so far and the
/// last one; g is the length so far and h = γ·|open| (Eq. (12)), γ times the copies still to
/// visit. γ at most the shortest transition keeps h admissible (exact, but exponential);
/// larger γ trades optimality for speed, as the paper says. States live in a pool of
/// OpenCapacity entries (a binary heap orders them, no heap memory): when it is full the search
/// stops growing and completes its best partial path greedily (nearest next copy), and says so
/// in `open_set_full`. improve_order() then polishes the result.
template <typename Scalar, std::size_t MaxNodes, std::size_t OpenCapacity>
class AStarOrdering {
  static constexpr std::size_t kWords = (MaxNodes + 31) / 32;

 public:
  /// out_of_range for a negative or non-finite γ; empty_input for no copies.
  Status solve(const TransitionCosts<Scalar, MaxNodes>& costs, Scalar gamma,
               Ordering<MaxNodes>& out) {
    const std::size_t n = costs.nodes();
    if (n == 0) {
      return Status::empty_input;
    }
    if (!is_finite(gamma) || gamma < Scalar(0)) {
      return Status::out_of_range;
    }
    used_ = 0;
    heap_size_ = 0;
    out.expansions = 0;
    out.open_set_full = false;
    push({Scalar(0), gamma * static_cast<Scalar>(n), kNone, 0, -1, {}});
    while (heap_size_ > 0) {
      const std::int32_t best = pop();
      const State state = pool_[static_cast<std::size_t>(best)];
      if (state.depth == n) {
        return finish(costs, best, out);
      }
      ++out.expansions;
      for (std::size_t k = 0; k < n; ++k) {
        if (visited(state, k)) {
          continue;
        }
        if (used_ == OpenCapacity) {
          out.open_set_full = true;
          return complete_greedily(costs, best, out);
        }
        State child = state;
        set_visited(child, k);
        child.g = state.g + (state.depth == 0 ? costs.start(k) : costs.distance(state.last, k));
        child.depth = static_cast<std::uint16_t>(state.depth + 1);
        child.g = child.depth == n ? child.g + costs.end(k) : child.g;
        child.f = child.g + gamma * static_cast<Scalar>(n - child.depth);
        child.last = static_cast<std::uint16_t>(k);
        child.parent = best;
        push(child);
      }
    }
    return Status::invalid_state;  // cannot happen: every expansion adds children until depth n
  }

 private:
  static constexpr std::uint16_t kNone = 0xFFFF;

  struct State {
    Scalar g;
    Scalar f;
    std::uint16_t last;
    std::uint16_t depth;
    std::int32_t parent;
    std::array<std::uint32_t, kWords> visited;
  };

  static bool visited(const State& s, std::size_t k) {
    return (s.visited[k / 32] >> (k % 32) & 1u) != 0;
  }
  static void set_visited(State& s, std::size_t k) { s.visited[k / 32] |= 1u << (k % 32); }

  void push(const State& state) {
    pool_[used_] = state;
    std::size_t i = heap_size_++;
    heap_[i] = static_cast<std::int32_t>(used_++);
    while (i > 0 && less(heap_[i], heap_[(i - 1) / 2])) {
      std::swap(heap_[i], heap_[(i - 1) / 2]);
      i = (i - 1) / 2;
    }
  }

  std::int32_t pop() {
    const std::int32_t top = heap_[0];
    heap_[0] = heap_[--heap_size_];
    std::size_t i = 0;
    for (;;) {
      const std::size_t left = 2 * i + 1;
      const std::size_t right = left + 1;
      std::size_t smallest = i;
      if (left < heap_size_ && less(heap_[left], heap_[smallest])) {
        smallest = left;
      }
      if (right < heap_size_ && less(heap_[right], heap_[smallest])) {
        smallest = right;
      }
      if (smallest == i) {
        return top;
      }
      std::swap(heap_[i], heap_[smallest]);
      i = smallest;
    }
  }

  // Lower f first; on ties the deeper state (closer to a complete path), then the older one,
  // so the search is deterministic.
  bool less(std::int32_t a, std::int32_t b) const {
    const State& x = pool_[static_cast<std::size_t>(a)];
    const State& y = pool_[static_cast<std::size_t>(b)];
    if (x.f != y.f) {
      return x.f < y.f;
    }
    if (x.depth != y.depth) {
      return x.depth > y.depth;
    }
    return a < b;
  }

  Status finish(const TransitionCosts<Scalar, MaxNodes>& costs, std::int32_t leaf,
                Ordering<MaxNodes>& out) {
    std::array<std::uint16_t, MaxNodes> reversed{};
    std::size_t count = 0;
    for (std::int32_t at = leaf; at >= 0 && pool_[static_cast<std::size_t>(at)].last != kNone;
         at = pool_[static_cast<std::size_t>(at)].parent) {
      reversed[count++] = pool_[static_cast<std::size_t>(at)].last;
    }
    out.order.clear();
    for (std::size_t k = count; k-- > 0;) {
      WIPER_TRY(out.order.push_back(reversed[k]));
    }
    out.length = static_cast<double>(costs.path_length(out.order.span()));
    return Status::ok;
  }

  Status complete_greedily(const TransitionCosts<Scalar, MaxNodes>& costs, std::int32_t from,
                           Ordering<MaxNodes>& out) {
    WIPER_TRY(finish(costs, from, out));
    State state = pool_[static_cast<std::size_t>(from)];
    const std::size_t n = costs.nodes();
    while (out.order.size() < n) {
      std::size_t next = n;
      for (std::size_t k = 0; k < n; ++k) {
        if (visited(state, k)) {
          continue;
        }
        const Scalar d = out.order.empty() ? costs.start(k) : costs.distance(out.order.back(), k);
        const Scalar best = next == n           ? Scalar(0)
                            : out.order.empty() ? costs.start(next)
                                                : costs.distance(out.order.back(), next);
        if (next == n || d < best) {
          next = k;
        }
      }
      set_visited(state, next);
      WIPER_TRY(out.order.push_back(static_cast<std::uint16_t>(next)));
    }
    out.length = static_cast<double>(costs.path_length(out.order.span()));
    return Status::ok;
  }

  std::array<State, OpenCapacity> pool_{};
  std::array<std::int32_t, OpenCapacity> heap_{};
  std::size_t used_ = 0;
  std::size_t heap_size_ = 0;
};

/// Improves an open path in place by 2-opt (reverse a stretch) and Or-opt (move a run of 1-3
/// copies elsewhere, either way round) until no move shortens it by more than a part in 10⁹. The
/// first copy may change unless a fixed start pins the path's beginning to it (it never does: the
/// start cost is part of the length, so the best first copy is found like any other).
template <typename Scalar, std::size_t MaxNodes>
void improve_order(const TransitionCosts<Scalar, MaxNodes>& costs, Ordering<MaxNodes>& ordering) {
  auto& order = ordering.order;
  const std::size_t n = order.size();
  if (n < 2) {
    return;
  }
  // Cost of the edge into position k (from the start for k = 0).
  auto into = [&](std::size_t k) {
    return k == 0 ? costs.start(order[0]) : costs.distance(order[k - 1], order[k]);
  };
  bool improved = true;
  while (improved) {
    improved = false;
    const Scalar before = costs.path_length(order.span());
    // 2-opt: reverse order[i..j]. Only the edges into i and out of j change (distances are
    // symmetric), with the start edge when i = 0 and the end edge when j is the last.
    for (std::size_t i = 0; i + 1 < n; ++i) {
      for (std::size_t j = i + 1; j < n; ++j) {
        const Scalar old_in = into(i);
        const Scalar old_out =
            j + 1 < n ? costs.distance(order[j], order[j + 1]) : costs.end(order[j]);
        const Scalar new_in =
            i == 0 ? costs.start(order[j]) : costs.distance(order[i - 1], order[j]);
        const Scalar new_out =
            j + 1 < n ? costs.distance(order[i], order[j + 1]) : costs.end(order[i]);
        if (new_in + new_out < (old_in + old_out) * (Scalar(1) - Scalar(1e-9))) {
          std::reverse(order.begin() + static_cast<std::ptrdiff_t>(i),
                       order.begin() + static_cast<std::ptrdiff_t>(j + 1));
          improved = true;
        }
      }
    }
    // Or-opt: move a run of 1..3 copies to another gap, forward or reversed, if that shortens
    // the path. Scored by the change of the few edges involved: O(n²) per run length.
    constexpr long kStart = -1;  // the tool's position, before the first copy
    constexpr long kEnd = -2;    // after the last copy: the edge to the end
    auto edge = [&](long from, long to) {
      if (to == kEnd) {
        return from == kStart ? Scalar(0) : costs.end(static_cast<std::size_t>(from));
      }
      return from == kStart
                 ? costs.start(static_cast<std::size_t>(to))
                 : costs.distance(static_cast<std::size_t>(from), static_cast<std::size_t>(to));
    };
    for (std::size_t length = 1; length <= 3 && length < n; ++length) {
      for (std::size_t i = 0; i + length <= n; ++i) {
        const long first = order[i];
        const long last = order[i + length - 1];
        const long prev = i == 0 ? kStart : static_cast<long>(order[i - 1]);
        const long next = i + length == n ? kEnd : static_cast<long>(order[i + length]);
        const Scalar removal = edge(prev, next) - edge(prev, first) - edge(last, next);
        // Gaps of the remaining sequence S (order without the run): between S[g-1] and S[g].
        auto remaining = [&](std::size_t k) {
          return static_cast<long>(k < i ? order[k] : order[k + length]);
        };
        Scalar best = Scalar(0);
        std::size_t best_gap = 0;
        bool best_reversed = false;
        for (std::size_t gap = 0; gap <= n - length; ++gap) {
          if (gap == i) {
            continue;  // where the run already is
          }
          const long a = gap == 0 ? kStart : remaining(gap - 1);
          const long b = gap == n - length ? kEnd : remaining(gap);
          const Scalar forward = edge(a, first) + edge(last, b) - edge(a, b);
          const Scalar reversed = edge(a, last) + edge(first, b) - edge(a, b);
          const Scalar change = removal + std::min(forward, reversed);
          if (change < best) {
            best = change;
            best_gap = gap;
            best_reversed = reversed < forward;
          }
        }
        if (best < -Scalar(1e-9) * costs.path_length(order.span())) {
          StaticVector<std::uint16_t, MaxNodes> moved;
          for (std::size_t k = 0; k <= n - length; ++k) {
            if (k == best_gap) {
              for (std::size_t r = 0; r < length; ++r) {
                (void)moved.push_back(order[best_reversed ? i + length - 1 - r : i + r]);
              }
            }
            if (k < n - length) {
              (void)moved.push_back(static_cast<std::uint16_t>(remaining(k)));
            }
          }
          order = moved;
          improved = true;
        }
      }
    }
    if (!(costs.path_length(order.span()) < before)) {
      improved = false;
    }
  }
  ordering.length = static_cast<double>(costs.path_length(order.span()));
}

/// Nearest-neighbour order starting with copy `first` (then always the closest unvisited).
template <typename Scalar, std::size_t MaxNodes>
void nearest_neighbour_order(const TransitionCosts<Scalar, MaxNodes>& costs, std::size_t first,
                             Ordering<MaxNodes>& out) {
  const std::size_t n = costs.nodes();
  std::array<bool, MaxNodes> visited{};
  out.order.clear();
  std::size_t current = first;
  for (std::size_t step = 0; step < n; ++step) {
    (void)out.order.push_back(static_cast<std::uint16_t>(current));
    visited[current] = true;
    std::size_t next = n;
    for (std::size_t k = 0; k < n; ++k) {
      if (!visited[k] &&
          (next == n || costs.distance(current, k) < costs.distance(current, next))) {
        next = k;
      }
    }
    current = next;
  }
  out.length = static_cast<double>(costs.path_length(out.order.span()));
}

/// The ordering the planner uses: A* (Eq. (12)) polished by improve_order(), and the same
/// polish from a nearest-neighbour order out of every first copy; the shortest wins. Ties keep
/// the earlier candidate, so the result is deterministic.
template <typename Scalar, std::size_t MaxNodes, std::size_t OpenCapacity>
Status order_copies(const TransitionCosts<Scalar, MaxNodes>& costs, Scalar gamma,
                    AStarOrdering<Scalar, MaxNodes, OpenCapacity>& astar, Ordering<MaxNodes>& out) {
  WIPER_TRY(astar.solve(costs, gamma, out));
  improve_order(costs, out);
  Ordering<MaxNodes> candidate;
  for (std::size_t first = 0; first < costs.nodes(); ++first) {
    nearest_neighbour_order(costs, first, candidate);
    improve_order(costs, candidate);
    if (candidate.length < out.length) {
      out.order = candidate.order;
      out.length = candidate.length;
    }
  }
  return Status::ok;
}

}  // namespace wiper
