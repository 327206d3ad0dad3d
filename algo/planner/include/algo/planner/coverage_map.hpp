#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/geometry/convex_raster.hpp"
#include "algo/geometry/footprint_raster.hpp"
#include "algo/planner/cell_bits.hpp"
#include "algo/planner/region.hpp"

namespace wiper {

/// The constants of Eq. (10). Integers, so that the running error is exact: an incremental
/// update and a full recompute agree to the last unit.
struct ErrorWeights {
  std::int32_t uncovered_inside = 20;  ///< d₁: an inside cell no copy covers
  std::int32_t extra_inside = 1;       ///< d₂: per cover of an inside cell beyond the first
  std::int32_t outside = 5;            ///< d₃: per cover of a cell outside the region
};

/// The three sums ERR weighs (Eq. (10)), and from them the plan's metrics (§1 of the notes):
/// coverage = 1 − uncovered / inside, overlap = extra / inside, spill = outside / inside.
struct CoverageCounts {
  std::int64_t inside = 0;                      ///< inside cells (the paper's R)
  std::int64_t uncovered = 0;                   ///< inside cells with p = 0
  std::int64_t next_to_keep_out = 0;            ///< inside cells next to a keep-out (best effort)
  std::int64_t uncovered_next_to_keep_out = 0;  ///< those of them with p = 0
  std::int64_t extra = 0;                       ///< Σ_inside max(p − 1, 0)
  std::int64_t outside_covers = 0;              ///< Σ_outside p (spill)

  bool operator==(const CoverageCounts&) const = default;
};

/// What a move would change: ERR and the count of uncovered required cells (inside cells not
/// next to a keep-out, see CoverageMap).
struct MoveDelta {
  std::int64_t error = 0;
  std::int64_t uncovered = 0;
};

/// Share of the required inside cells covered: inside cells beside a keep-out are left out,
/// since a convex copy may be unable to cover such a cell whole without touching the keep-out
/// (they still count in ERR, so copies cover them where they can).
inline double required_coverage(const CoverageCounts& sums) {
  const std::int64_t required = sums.inside - sums.next_to_keep_out;
  const std::int64_t uncovered = sums.uncovered - sums.uncovered_next_to_keep_out;
  return required <= 0 ? 1.0 : 1.0 - static_cast<double>(uncovered) / static_cast<double>(required);
}

/// The count raster p_ij of the paper (§III-A) with the error of Eqs. (10)-(11) kept current.
/// Adding or removing one copy touches only that copy's cells; a move touches only the cells
/// in one footprint and not the other. forbidden_cells() is the raster half of the keep-out
/// test (CoverageLayout adds the exact half).
template <std::size_t MaxCells>
class CoverageMap {
 public:
  /// The largest weight: a row's change of ERR then fits 32 bits (4 096 cells × 65 535).
  static constexpr std::int32_t kMaxWeight = 65535;

  /// Starts empty (no copies) on `region`'s raster. out_of_range for a weight below 0 or
  /// above kMaxWeight.
  template <typename Scalar, std::size_t V, std::size_t K>
  Status reset(const Region<Scalar, V, K, MaxCells>& region, const ErrorWeights& weights = {}) {
    if (!valid(weights)) {
      return Status::out_of_range;
    }
    weights_ = weights;
    columns_ = region.grid().columns;
    rows_ = region.grid().rows;
    cells_ = region.grid().cells();
    std::int64_t beside = 0;
    near_bits_.clear();
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < columns_; ++c) {
        const std::size_t i = region.grid().index(c, r);
        classes_[i] = region.cell(c, r);
        counts_[i] = 0;
        beside_keep_out_[i] = region.best_effort(c, r) ? 1 : 0;
        beside += beside_keep_out_[i];
        kinds_[i] = classes_[i] == CellClass::outside
                        ? kOutside
                        : (is_forbidden(classes_[i]) || classes_[i] == CellClass::wiped
                               ? kNoGain
                               : (beside_keep_out_[i] != 0 ? kBestEffort : kRequired));
        near_bits_.set(i, region.near_keep_out(c, r));
      }
    }
    set_gains();
    error_ = static_cast<std::int64_t>(region.inside_cells()) * weights.uncovered_inside;
    counts_sum_ = CoverageCounts{static_cast<std::int64_t>(region.inside_cells()),
                                 static_cast<std::int64_t>(region.inside_cells()),
                                 beside,
                                 beside,
                                 0,
                                 0};
    return Status::ok;
  }

  /// Other weights for ERR with the covers as they are (the gains and ERR recomputed, a pass
  /// over the cells). out_of_range as reset(), and nothing changed.
  Status set_weights(const ErrorWeights& weights) {
    if (!valid(weights)) {
      return Status::out_of_range;
    }
    weights_ = weights;
    set_gains();
    error_ = full_error();
    return Status::ok;
  }

  /// Adds one copy (a FootprintRaster or a ConvexFootprintRaster). over_capacity (and nothing
  /// changed) if a cell would pass 65 535 covers.
  template <typename Raster>
  Status add(const Raster& footprint) {
    return apply(footprint, +1);
  }
  /// Removes a copy added before. invalid_state (and nothing changed) if a cell has no cover
  /// to remove: the footprint was not added.
  template <typename Raster>
  Status remove(const Raster& footprint) {
    return apply(footprint, -1);
  }

  /// ERR, Eq. (11), kept current by add() and remove().
  std::int64_t error() const { return error_; }

  /// Moves a copy from `from` to `to` (both as added before): only the cells in one footprint
  /// and not the other change. invalid_state / over_capacity and nothing changed, as remove()
  /// and add().
  template <typename Raster>
  Status move(const Raster& from, const Raster& to) {
    const int first = std::min(from.first_row, to.first_row);
    const int end = std::max(from.first_row + static_cast<int>(from.rows()),
                             to.first_row + static_cast<int>(to.rows()));
    for (int pass = 0; pass < 2; ++pass) {  // check, then change
      for (int row = first; row < end; ++row) {
        if constexpr (Raster::one_span_per_row) {
          WIPER_TRY(change_quarters(pass, row, quarters(span_at(from, row), span_at(to, row))));
          continue;
        }
        const std::span<const CellSpan> a = spans_at(from, row);
        const std::span<const CellSpan> b = spans_at(to, row);
        bool refused = false;
        int refused_sign = 0;
        for_each_row_difference(a, b, [&](int begin, int stop, int sign) {
          if (pass == 0 && !refused && !can_change(row, begin, stop, sign)) {
            refused = true;
            refused_sign = sign;
          }
          if (pass == 1) {
            change(row, begin, stop, sign);
          }
        });
        if (refused) {
          return refused_sign < 0 ? Status::invalid_state : Status::over_capacity;
        }
      }
    }
    return Status::ok;
  }

  /// Calls each(first, end, −1) for the columns in `a` and not in `b`, each(first, end, +1)
  /// for those in `b` and not in `a` (one row's wiped spans before and after a move).
  template <typename Each>
  static void for_each_row_difference(std::span<const CellSpan> a, std::span<const CellSpan> b,
                                      Each&& each) {
    if (a.size() <= 1 && b.size() <= 1) {  // a convex footprint's rows: four spans at most
      for (const auto& span : quarters(a, b).spans) {
        each(span[0], span[1], span[2]);
      }
      return;
    }
    for_each_span_difference(a, b, [&](int first, int end) { each(first, end, -1); });
    for_each_span_difference(b, a, [&](int first, int end) { each(first, end, +1); });
  }

  /// row_delta() for rows of several spans each (a footprint that is not convex).
  void row_delta(int row, std::span<const CellSpan> a, std::span<const CellSpan> b,
                 MoveDelta& delta) const {
    if (a.size() <= 1 && b.size() <= 1) {
      row_delta(row, a.empty() ? CellSpan{0, 0} : a[0], b.empty() ? CellSpan{0, 0} : b[0], delta);
      return;
    }
    const std::size_t base = index(0, row);
    const std::uint16_t* p = counts_.data() + base;
    const std::uint8_t* kind = kinds_.data() + base;
    std::int32_t error = 0;
    std::int32_t uncovered = 0;
    for_each_row_difference(a, b, [&](int first, int end, int sign) {
      const std::int32_t* error_gain = sign < 0 ? remove_error_ : add_error_;
      const std::int32_t* uncovered_gain = sign < 0 ? remove_uncovered_ : add_uncovered_;
      const std::uint16_t edge = sign < 0 ? std::uint16_t{1} : std::uint16_t{0};
      for (int c = first; c < end; ++c) {
        const unsigned slot = kind[c] + (p[c] == edge ? 1u : 0u);
        error += error_gain[slot];
        uncovered += uncovered_gain[slot];
      }
    });
    delta.error += error;
    delta.uncovered += uncovered;
  }

  /// Adds to `delta` the change on `row` when the covered-whole cells `from` (clipped to the
  /// grid) become `to`: a ∖ b loses a cover, b ∖ a gains one, a ∩ b is unchanged.
  void row_delta(int row, CellSpan a, CellSpan b, MoveDelta& delta) const {
    if (a.end <= a.first) {
      a = {b.first, b.first};
    }
    if (b.end <= b.first) {
      b = {a.first, a.first};
    }
    const std::size_t base = index(0, row);
    const std::uint16_t* p = counts_.data() + base;
    const std::uint8_t* kind = kinds_.data() + base;
    std::int32_t error = 0;  // fits: a row has at most 4 096 cells, a weight is <= kMaxWeight
    std::int32_t uncovered = 0;
    // Branch-free: the gain by kind and by whether the count is at its edge (p = 1 when
    // removing a cover, p = 0 when adding one).
    auto sum = [&](int first, int end, const std::int32_t* error_gain,
                   const std::int32_t* uncovered_gain, std::uint16_t edge) {
      for (int c = first; c < end; ++c) {
        const unsigned slot = kind[c] + (p[c] == edge ? 1u : 0u);
        error += error_gain[slot];
        uncovered += uncovered_gain[slot];
      }
    };
    sum(a.first, std::min(a.end, b.first), remove_error_, remove_uncovered_, 1);
    sum(std::max(a.first, b.end), a.end, remove_error_, remove_uncovered_, 1);
    sum(b.first, std::min(b.end, a.first), add_error_, add_uncovered_, 0);
    sum(std::max(b.first, a.end), b.end, add_error_, add_uncovered_, 0);
    delta.error += error;
    delta.uncovered += uncovered;
  }

  /// Whether any of columns [first, end) of `row` is near a keep-out (Region::near_keep_out:
  /// forbidden, or grazed by a keep-out and its clearance). A word of the cells' bits at a
  /// time: the annealer asks it for every row of every proposed copy on a table with keep-outs.
  bool near_keep_out_in(int row, int first, int end) const {
    return end > first && near_bits_.any_in(index(first, row), index(end - 1, row));
  }

  /// ERR summed over every cell from scratch: what error() must always equal.
  std::int64_t full_error() const {
    std::int64_t sum = 0;
    for (std::size_t i = 0; i < cells_; ++i) {
      sum += cell_error(classes_[i], counts_[i]);
    }
    return sum;
  }

  /// The sums behind ERR, kept current like error().
  const CoverageCounts& counts() const { return counts_sum_; }

  /// The same sums from scratch.
  CoverageCounts full_counts() const {
    CoverageCounts sums{};
    for (std::size_t i = 0; i < cells_; ++i) {
      const std::uint16_t p = counts_[i];
      if (classes_[i] == CellClass::inside) {
        ++sums.inside;
        sums.uncovered += p == 0 ? 1 : 0;
        sums.next_to_keep_out += beside_keep_out_[i];
        sums.uncovered_next_to_keep_out += p == 0 ? beside_keep_out_[i] : 0;
        sums.extra += p > 1 ? p - 1 : 0;
      } else if (classes_[i] == CellClass::outside) {
        sums.outside_covers += p;
      }
    }
    return sums;
  }

  const ErrorWeights& weights() const { return weights_; }

  /// Whether a footprint touches a cell near a keep-out (Region::near_keep_out): only then
  /// need a move be tested against the polygons.
  template <typename Raster>
  bool touches_near_keep_out(const Raster& footprint) const {
    for (std::size_t k = 0; k < footprint.outer.size(); ++k) {
      if (near_keep_out_in(footprint.first_row + static_cast<int>(k), footprint.outer[k].first,
                           footprint.outer[k].end)) {
        return true;
      }
    }
    return false;
  }

  /// Count of blocked cells among a footprint's touched cells.
  template <typename Raster>
  std::int64_t blocked_cells(const Raster& footprint) const {
    return touched_where(footprint, [](CellClass kind) { return kind == CellClass::blocked; });
  }

  /// Count of a footprint's touched cells whose class passes `test`.
  template <typename Raster, typename Test>
  std::int64_t touched_where(const Raster& footprint, Test test) const {
    std::int64_t hits = 0;
    for (std::size_t k = 0; k < footprint.outer.size(); ++k) {
      const int row = footprint.first_row + static_cast<int>(k);
      for (int c = footprint.outer[k].first; c < footprint.outer[k].end; ++c) {
        hits += test(classes_[index(c, row)]) ? 1 : 0;
      }
    }
    return hits;
  }

  std::uint16_t count(int column, int row) const { return counts_[index(column, row)]; }
  /// Whether an inside cell is beside a forbidden one (best effort, see required_coverage).
  bool beside_keep_out(int column, int row) const {
    return beside_keep_out_[index(column, row)] != 0;
  }

  /// Eq. (10) for one cell with p covers.
  std::int64_t cell_error(CellClass kind, std::uint32_t p) const {
    switch (kind) {
      case CellClass::inside:
        return p == 0 ? weights_.uncovered_inside
                      : static_cast<std::int64_t>(weights_.extra_inside) * (p - 1);
      case CellClass::outside:
        return static_cast<std::int64_t>(weights_.outside) * p;
      case CellClass::forbidden:  // never covered in a valid layout: contacts count apart
      case CellClass::blocked:
      case CellClass::wiped:  // free either way
        return 0;
    }
    return 0;
  }

 private:
  struct Quarters {
    int spans[4][3];
  };

  // move()'s passes over four spans of a row: 0 checks, 1 changes.
  Status change_quarters(int pass, int row, const Quarters& q) {
    for (const auto& span : q.spans) {
      if (pass == 0 && !can_change(row, span[0], span[1], span[2])) {
        return span[2] < 0 ? Status::invalid_state : Status::over_capacity;
      }
      if (pass == 1) {
        change(row, span[0], span[1], span[2]);
      }
    }
    return Status::ok;
  }

  // a ∖ b (−1) and b ∖ a (+1) of two rows of at most one span each, as four spans.
  static Quarters quarters(std::span<const CellSpan> a, std::span<const CellSpan> b) {
    return quarters(a.empty() ? CellSpan{0, 0} : a[0], b.empty() ? CellSpan{0, 0} : b[0]);
  }
  static Quarters quarters(CellSpan sa, CellSpan sb) {
    if (sa.end <= sa.first) {
      sa = {sb.first, sb.first};
    }
    if (sb.end <= sb.first) {
      sb = {sa.first, sa.first};
    }
    return {{{sa.first, std::min<int>(sa.end, sb.first), -1},
             {std::max<int>(sa.first, sb.end), sa.end, -1},
             {sb.first, std::min<int>(sb.end, sa.first), +1},
             {std::max<int>(sb.first, sa.end), sb.end, +1}}};
  }

  static bool valid(const ErrorWeights& w) {
    return w.uncovered_inside >= 0 && w.extra_inside >= 0 && w.outside >= 0 &&
           w.uncovered_inside <= kMaxWeight && w.extra_inside <= kMaxWeight &&
           w.outside <= kMaxWeight;
  }

  // Marginal gains by [kind][at the edge]: Eq. (10) for one cover more or less.
  void set_gains() {
    const ErrorWeights& weights = weights_;
    const std::int32_t d1 = weights.uncovered_inside;
    const std::int32_t d2 = weights.extra_inside;
    const std::int32_t d3 = weights.outside;
    const std::int32_t add_error[8] = {d3, d3, d2, -d1, d2, -d1, 0, 0};
    const std::int32_t remove_error[8] = {-d3, -d3, -d2, d1, -d2, d1, 0, 0};
    const std::int32_t add_uncovered[8] = {0, 0, 0, -1, 0, 0, 0, 0};
    const std::int32_t remove_uncovered[8] = {0, 0, 0, 1, 0, 0, 0, 0};
    for (int k = 0; k < 8; ++k) {
      add_error_[k] = add_error[k];
      remove_error_[k] = remove_error[k];
      add_uncovered_[k] = add_uncovered[k];
      remove_uncovered_[k] = remove_uncovered[k];
    }
  }

  template <typename Raster>
  static CellSpan span_at(const Raster& raster, int row) {  // one span a row
    const int k = row - raster.first_row;
    if (k < 0 || k >= static_cast<int>(raster.inner.size())) {
      return {0, 0};
    }
    return raster.inner[static_cast<std::size_t>(k)];
  }

  template <typename Raster>
  static std::span<const CellSpan> spans_at(const Raster& raster, int row) {
    const int k = row - raster.first_row;
    if (k < 0 || k >= static_cast<int>(raster.rows())) {
      return {};
    }
    return raster.spans(static_cast<std::size_t>(k));
  }

  std::size_t index(int column, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) +
           static_cast<std::size_t>(column);
  }

  template <typename Raster>
  Status apply(const Raster& footprint, int sign) {
    if constexpr (Raster::one_span_per_row) {
      for (std::size_t k = 0; k < footprint.inner.size(); ++k) {    // check first: a refusal
        const int row = footprint.first_row + static_cast<int>(k);  // changes nothing
        if (!can_change(row, footprint.inner[k].first, footprint.inner[k].end, sign)) {
          return sign < 0 ? Status::invalid_state : Status::over_capacity;
        }
      }
      for (std::size_t k = 0; k < footprint.inner.size(); ++k) {
        change(footprint.first_row + static_cast<int>(k), footprint.inner[k].first,
               footprint.inner[k].end, sign);
      }
      return Status::ok;
    }
    // Check first, so a refused update changes nothing.
    for (std::size_t k = 0; k < footprint.rows(); ++k) {
      const int row = footprint.first_row + static_cast<int>(k);
      for (const CellSpan& span : footprint.spans(k)) {
        if (!can_change(row, span.first, span.end, sign)) {
          return sign < 0 ? Status::invalid_state : Status::over_capacity;
        }
      }
    }
    for (std::size_t k = 0; k < footprint.rows(); ++k) {
      const int row = footprint.first_row + static_cast<int>(k);
      for (const CellSpan& span : footprint.spans(k)) {
        change(row, span.first, span.end, sign);
      }
    }
    return Status::ok;
  }

  // Whether every cell of [first, end) on `row` can take one cover more (sign > 0) or less.
  bool can_change(int row, int first, int end, int sign) const {
    const std::uint16_t limit = sign < 0 ? 0 : 0xFFFF;
    for (int c = first; c < end; ++c) {
      if (counts_[index(c, row)] == limit) {
        return false;
      }
    }
    return true;
  }

  void change(int row, int first, int end, int sign) {
    for (int c = first; c < end; ++c) {
      const std::size_t i = index(c, row);
      const std::uint16_t before = counts_[i];
      const auto after = static_cast<std::uint16_t>(before + sign);
      error_ += cell_error(classes_[i], after) - cell_error(classes_[i], before);
      counts_[i] = after;
      if (classes_[i] == CellClass::inside) {
        const int uncovered = (after == 0 ? 1 : 0) - (before == 0 ? 1 : 0);
        counts_sum_.uncovered += uncovered;
        counts_sum_.uncovered_next_to_keep_out += beside_keep_out_[i] != 0 ? uncovered : 0;
        counts_sum_.extra += sign > 0 ? (before > 0 ? 1 : 0) : (after > 0 ? -1 : 0);
      } else if (classes_[i] == CellClass::outside) {
        counts_sum_.outside_covers += sign;
      }
    }
  }

  ErrorWeights weights_{0, 0, 0};  // zero, so a static map stays in .bss
  int columns_ = 0;
  int rows_ = 0;
  std::size_t cells_ = 0;
  std::int64_t error_ = 0;
  CoverageCounts counts_sum_{};
  // The move delta's gains (set_gains()), before the cell arrays: near the object's address.
  std::int32_t add_error_[8] = {};
  std::int32_t remove_error_[8] = {};
  std::int32_t add_uncovered_[8] = {};
  std::int32_t remove_uncovered_[8] = {};
  std::array<CellClass, MaxCells> classes_{};
  std::array<std::uint16_t, MaxCells> counts_{};
  std::array<std::uint8_t, MaxCells> beside_keep_out_{};
  // Per cell, one of four kinds (stored doubled: the first slot of its pair in the gain
  // tables) for the branch-free move delta.
  static constexpr std::uint8_t kOutside = 0;
  static constexpr std::uint8_t kRequired = 2;    // inside, counted by the coverage target
  static constexpr std::uint8_t kBestEffort = 4;  // inside, next to a keep-out
  static constexpr std::uint8_t kNoGain = 6;      // forbidden (never covered), or wiped already
  std::array<std::uint8_t, MaxCells> kinds_{};
  CellBits<MaxCells> near_bits_;  // near_keep_out_in()'s
};

}  // namespace wiper
