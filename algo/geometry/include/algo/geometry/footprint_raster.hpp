#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "algo/core/static_vector.hpp"
#include "algo/geometry/convex_raster.hpp"

namespace wiper {

/// A footprint on a grid, convex or not, as row spans from `first_row` up: per row, `outer` —
/// the extent of the cells it touches (one span: for a non-convex footprint a superset, which
/// errs on the safe side where it must avoid keep-outs), and the cells it wipes as spans in
/// increasing column, disjoint (none, one, or several where the footprint is not convex).
template <std::size_t MaxRows, std::size_t MaxSpans>
struct FootprintRaster {
  int first_row = 0;
  StaticVector<CellSpan, MaxRows> outer;
  bool clipped = false;  ///< the footprint reaches past the grid
  static constexpr bool one_span_per_row = false;

  std::size_t rows() const { return outer.size(); }
  /// The wiped spans of row k (0 … rows() − 1).
  std::span<const CellSpan> spans(std::size_t k) const {
    const std::size_t begin = k == 0 ? 0 : row_end_[k - 1];
    return {inner_.data() + begin, row_end_[k] - begin};
  }
  std::size_t span_count() const { return inner_.size(); }

  void clear(int first) {
    first_row = first;
    outer.clear();
    inner_.clear();
    row_end_.clear();
    clipped = false;
  }
  /// Appends the next row. over_capacity (and nothing added) beyond MaxRows or MaxSpans.
  Status add_row(CellSpan touched, std::span<const CellSpan> wiped) {
    if (outer.size() == MaxRows || inner_.size() + wiped.size() > MaxSpans) {
      return Status::over_capacity;
    }
    for (const CellSpan& s : wiped) {
      (void)inner_.push_back(s);
    }
    (void)outer.push_back(touched);
    return row_end_.push_back(static_cast<std::uint16_t>(inner_.size()));
  }

 private:
  StaticVector<CellSpan, MaxSpans> inner_;
  StaticVector<std::uint16_t, MaxRows> row_end_;
  static_assert(MaxSpans <= 0xFFFF, "row ends are 16-bit");
};

/// Calls emit(first, end) for each run of the columns in `a` and not in `b`; both hold
/// disjoint spans in increasing column (empty ones are skipped).
template <typename Emit>
void for_each_span_difference(std::span<const CellSpan> a, std::span<const CellSpan> b,
                              Emit&& emit) {
  std::size_t j = 0;
  for (const CellSpan& s : a) {
    if (s.end <= s.first) {
      continue;
    }
    int first = s.first;
    while (j < b.size() && b[j].end <= first) {
      ++j;
    }
    for (std::size_t k = j; k < b.size() && b[k].first < s.end && first < s.end; ++k) {
      if (b[k].end <= b[k].first) {
        continue;
      }
      if (b[k].first > first) {
        emit(first, static_cast<int>(b[k].first));
      }
      first = b[k].end > first ? b[k].end : first;
    }
    if (first < s.end) {
      emit(first, static_cast<int>(s.end));
    }
  }
}

}  // namespace wiper
