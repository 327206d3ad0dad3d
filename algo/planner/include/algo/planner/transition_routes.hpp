#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "algo/core/static_vector.hpp"
#include "algo/geometry/polygon.hpp"
#include "algo/planner/region.hpp"

namespace wiper {

/// Routes of the tool between copies (§7 of the issue: the tool stays on the table, so a
/// transition never crosses a keep-out). A straight segment where it keeps `clearance` (the
/// tool's radius) from every keep-out — checked exactly against the polygons — and otherwise
/// the shortest 8-connected path over free cells (A* with the octile distance), pulled taut:
/// each waypoint is dropped while the segment skipping it stays clear.
///
/// A cell is free when its centre lies `clearance` + half a cell diagonal from every keep-out,
/// so that every step between neighbouring free centres keeps the clearance (each point of a
/// step is within half a diagonal of one of its ends).
template <typename Scalar, std::size_t MaxVertices, std::size_t MaxKeepOuts, std::size_t MaxCells>
class TransitionRouter {
 public:
  using RegionType = Region<Scalar, MaxVertices, MaxKeepOuts, MaxCells>;
  using Point = Point2<Scalar>;

  /// The free cells of `region` for a tool of radius `clearance_m` (>= 0, finite).
  Status build(const RegionType& region, Scalar clearance_m) {
    if (!is_finite(clearance_m)) {
      return Status::non_finite_input;
    }
    if (clearance_m < Scalar(0)) {
      return Status::out_of_range;
    }
    region_ = &region;
    clearance_ = clearance_m;
    const auto& grid = region.grid();
    const Scalar margin = clearance_m + grid.cell_m * Scalar(0.7072);  // half diagonal, rounded up
    for (int r = 0; r < grid.rows; ++r) {
      for (int c = 0; c < grid.columns; ++c) {
        const Point centre = centre_of(c, r);
        bool free = true;
        for (const auto& keep_out : region.keep_outs()) {
          free = free && keep_out.squared_distance_to_segment(centre, centre) >= margin * margin;
        }
        free_[grid.index(c, r)] = free ? 1 : 0;
      }
    }
    cost_.fill(kInfinity);  // what search() keeps between searches
    heap_index_.fill(-1);
    return Status::ok;
  }

  /// Whether the straight segment ab keeps the clearance from every keep-out.
  bool clear(const Point& a, const Point& b) const {
    for (const auto& keep_out : region_->keep_outs()) {
      const Scalar d2 = keep_out.squared_distance_to_segment(a, b);
      if (d2 == Scalar(0) || d2 < clearance_ * clearance_) {
        return false;
      }
    }
    return true;
  }

  /// The shortest route found from a to b: `via` gets its inner waypoints (none when the
  /// straight segment is clear), `length` its length. unreachable when the keep-outs cut a off
  /// from b or an end is inside a keep-out's clearance; over_capacity for more than MaxVia
  /// waypoints; non_finite_input for NaN/Inf ends.
  template <std::size_t MaxVia>
  Status route(const Point& a, const Point& b, StaticVector<Point, MaxVia>& via, Scalar& length) {
    if (!is_finite(a.x()) || !is_finite(a.y()) || !is_finite(b.x()) || !is_finite(b.y())) {
      return Status::non_finite_input;
    }
    via.clear();
    if (clear(a, b)) {
      length = (b - a).norm();
      return Status::ok;
    }
    int start = -1;
    int goal = -1;
    if (!entry_cell(a, start) || !entry_cell(b, goal)) {
      return Status::unreachable;
    }
    WIPER_TRY(search(start, goal));
    // The cell path, goal to start, then pulled taut from a: from each corner, the farthest
    // later point still in clear sight is the next. Points: 0 = b, 1 … m = cells (goal first),
    // m + 1 = a.
    path_.clear();
    for (int cell = goal;; cell = parent_of(cell)) {
      WIPER_TRY(path_.push_back(cell));
      if (cell == start) {
        break;
      }
    }
    const std::size_t last = path_.size() + 1;
    auto point_at = [&](std::size_t k) {
      return k == 0 ? b : (k == last ? a : centre_of(path_[k - 1]));
    };
    std::size_t at = last;
    Point from = a;
    length = Scalar(0);
    while (at > 0) {
      std::size_t next = at - 1;
      for (std::size_t k = 0; k + 1 < at; ++k) {  // k = 0 is b, the farthest
        if (clear(from, point_at(k))) {
          next = k;
          break;
        }
      }
      const Point to = point_at(next);
      length += (to - from).norm();
      from = to;
      if (next > 0) {
        WIPER_TRY(via.push_back(from));
      }
      at = next;
    }
    return Status::ok;
  }

 private:
  static constexpr Scalar kInfinity = std::numeric_limits<Scalar>::infinity();

  Point centre_of(int column, int row) const {
    const auto& grid = region_->grid();
    return Point(grid.origin_x + grid.cell_m * (static_cast<Scalar>(column) + Scalar(0.5)),
                 grid.origin_y + grid.cell_m * (static_cast<Scalar>(row) + Scalar(0.5)));
  }
  Point centre_of(int cell) const {
    const int columns = region_->grid().columns;
    return centre_of(cell % columns, cell / columns);
  }

  // A free cell near p whose centre p sees in the clear: p's own, or one within 3 rings.
  bool entry_cell(const Point& p, int& cell) const {
    const auto& grid = region_->grid();
    // Off the grid (a copy hanging over the table's edge): from the nearest cells on it.
    const Scalar column = std::floor((p.x() - grid.origin_x) / grid.cell_m);
    const Scalar row = std::floor((p.y() - grid.origin_y) / grid.cell_m);
    const int pc =
        static_cast<int>(std::clamp(column, Scalar(0), static_cast<Scalar>(grid.columns - 1)));
    const int pr = static_cast<int>(std::clamp(row, Scalar(0), static_cast<Scalar>(grid.rows - 1)));
    Scalar best = kInfinity;
    for (int ring = 0; ring <= 3 && best == kInfinity; ++ring) {
      for (int r = pr - ring; r <= pr + ring; ++r) {
        for (int c = pc - ring; c <= pc + ring; ++c) {
          if (c < 0 || r < 0 || c >= grid.columns || r >= grid.rows ||
              free_[grid.index(c, r)] == 0) {
            continue;
          }
          const Point centre = centre_of(c, r);
          const Scalar d = (centre - p).squaredNorm();
          if (d < best && clear(p, centre)) {
            best = d;
            cell = static_cast<int>(grid.index(c, r));
          }
        }
      }
    }
    return best != kInfinity;
  }

  // A* over free cells, 8-connected.
  // Every cell's cost is infinite and no cell is in the heap between searches (build() sets
  // them all; a search resets only the cells it reached, listed in path_, which is free until
  // the route is read back): a short route costs its own cells, not the grid's.
  Status search(int start, int goal) {
    const Status found = expand(start, goal);
    for (const std::int32_t cell : path_) {
      cost_[static_cast<std::size_t>(cell)] = kInfinity;
      heap_index_[static_cast<std::size_t>(cell)] = -1;
    }
    path_.clear();
    return found;
  }

  Status expand(int start, int goal) {
    const auto& grid = region_->grid();
    path_.clear();
    heap_size_ = 0;
    goal_ = goal;
    cost_[static_cast<std::size_t>(start)] = Scalar(0);
    (void)path_.push_back(start);  // capacity: each cell once
    parent_[static_cast<std::size_t>(start)] = kStart;
    push(start);
    while (heap_size_ > 0) {
      const int cell = pop();
      if (cell == goal) {
        return Status::ok;
      }
      const int c = cell % grid.columns;
      const int r = cell / grid.columns;
      for (int k = 0; k < 8; ++k) {
        const int nc = c + kDc[k];
        const int nr = r + kDr[k];
        if (nc < 0 || nr < 0 || nc >= grid.columns || nr >= grid.rows) {
          continue;
        }
        const auto next = static_cast<int>(grid.index(nc, nr));
        if (free_[static_cast<std::size_t>(next)] == 0) {
          continue;
        }
        const Scalar step = k < 4 ? grid.cell_m : grid.cell_m * Scalar(1.41421356);
        const Scalar g = cost_[static_cast<std::size_t>(cell)] + step;
        if (g < cost_[static_cast<std::size_t>(next)]) {
          if (cost_[static_cast<std::size_t>(next)] == kInfinity) {
            (void)path_.push_back(next);  // first reached
          }
          cost_[static_cast<std::size_t>(next)] = g;
          parent_[static_cast<std::size_t>(next)] = static_cast<std::uint8_t>(k);
          push(next);
        }
      }
    }
    return Status::unreachable;
  }

  static constexpr int kDc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static constexpr int kDr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  static constexpr std::uint8_t kStart = 8;

  // The cell a cell was reached from (parents are stored as the step taken, one byte).
  int parent_of(int cell) const {
    const std::uint8_t k = parent_[static_cast<std::size_t>(cell)];
    return cell - kDc[k] - kDr[k] * region_->grid().columns;
  }

  // The octile distance to the goal: consistent, so a cell is final when it leaves the heap.
  Scalar heuristic(int cell) const {
    const auto& grid = region_->grid();
    const int row = cell / grid.columns;
    const int goal_row = goal_ / grid.columns;
    const Scalar dx = abs(static_cast<Scalar>(cell % grid.columns - goal_ % grid.columns));
    const Scalar dy = abs(static_cast<Scalar>(row - goal_row));
    const Scalar lo = dx < dy ? dx : dy;
    const Scalar hi = dx < dy ? dy : dx;
    return grid.cell_m * (hi + (Scalar(1.41421356) - Scalar(1)) * lo);
  }

  // Indexed binary min-heap on f = cost + heuristic, with decrease-key (a cell is in the heap
  // at most once).
  void push(int cell) {
    const auto c = static_cast<std::size_t>(cell);
    std::int32_t at = heap_index_[c];
    if (at < 0) {
      at = heap_size_++;
      heap_[static_cast<std::size_t>(at)] = cell;
    }
    sift_up(at);
  }
  int pop() {
    const int top = heap_[0];
    heap_index_[static_cast<std::size_t>(top)] = -2;  // closed
    --heap_size_;
    if (heap_size_ > 0) {
      heap_[0] = heap_[static_cast<std::size_t>(heap_size_)];
      heap_index_[static_cast<std::size_t>(heap_[0])] = 0;
      sift_down(0);
    }
    return top;
  }
  bool before(int a, int b) const {
    const Scalar fa = cost_[static_cast<std::size_t>(a)] + heuristic(a);
    const Scalar fb = cost_[static_cast<std::size_t>(b)] + heuristic(b);
    return fa < fb || (fa == fb && a < b);  // ties by index: deterministic
  }
  void place(std::int32_t at, int cell) {
    heap_[static_cast<std::size_t>(at)] = cell;
    heap_index_[static_cast<std::size_t>(cell)] = at;
  }
  void sift_up(std::int32_t at) {
    const int cell = heap_[static_cast<std::size_t>(at)];
    while (at > 0) {
      const std::int32_t up = (at - 1) / 2;
      if (!before(cell, heap_[static_cast<std::size_t>(up)])) {
        break;
      }
      place(at, heap_[static_cast<std::size_t>(up)]);
      at = up;
    }
    place(at, cell);
  }
  void sift_down(std::int32_t at) {
    const int cell = heap_[static_cast<std::size_t>(at)];
    while (true) {
      std::int32_t child = 2 * at + 1;
      if (child >= heap_size_) {
        break;
      }
      if (child + 1 < heap_size_ && before(heap_[static_cast<std::size_t>(child) + 1],
                                           heap_[static_cast<std::size_t>(child)])) {
        ++child;
      }
      if (!before(heap_[static_cast<std::size_t>(child)], cell)) {
        break;
      }
      place(at, heap_[static_cast<std::size_t>(child)]);
      at = child;
    }
    place(at, cell);
  }

  const RegionType* region_ = nullptr;
  Scalar clearance_ = Scalar(0);
  std::array<std::uint8_t, MaxCells> free_{};
  std::array<Scalar, MaxCells> cost_{};
  std::array<std::uint8_t, MaxCells> parent_{};
  std::array<std::int32_t, MaxCells> heap_index_{};
  std::array<std::int32_t, MaxCells> heap_{};
  std::int32_t heap_size_ = 0;
  StaticVector<std::int32_t, MaxCells> path_;
  int goal_ = 0;
};

}  // namespace wiper
