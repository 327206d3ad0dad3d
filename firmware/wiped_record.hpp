#pragma once

#include <cmath>
#include <cstddef>

#include "algo/core/point2.hpp"
#include "algo/core/status.hpp"
#include "algo/geometry/grid.hpp"
#include "algo/planner/cell_bits.hpp"
#include "algo/planner/region.hpp"
#include "capacities.hpp"

namespace wiper::firmware {

/// The board's own record of what its tool wiped (issue 18's re-wipe): samples on a square grid
/// over the plan's raster, each wanted (on the table, clear of the keep-outs' band, within the
/// arm's reach) or not, and wiped once the tool's contact disc has held it while pressing. It is
/// the bench's measure made on the board, from the tool point the kinematics measure and the
/// contact force the joint torques estimate: `rewipe` plans what it shows missed. Allocation-
/// free; the bits are written by one context at a time (marks in EXECUTE, the rest outside it).
class WipedRecord {
 public:
  /// The disc spans at most this many samples across: a mark costs at most its square.
  static constexpr int kSamplesAcrossTool = 6;
  /// Samples per raster cell along a side, at most (the spacing is the larger of a half cell
  /// and the tool's diameter over kSamplesAcrossTool).
  static constexpr int kSamplesPerCell = 2;
  static constexpr std::size_t kMaxSamples = kMaxCells * kSamplesPerCell * kSamplesPerCell;

  /// Starts the record afresh, nothing wiped, over `region`'s raster (as planned: its keep-outs and
  /// the cells beyond reach), for a tool of `tool_radius_m` (> 0) and a band `band_m` round each
  /// keep-out that is not wanted. out_of_range for a radius or band out of range, nothing
  /// changed; over_capacity for a raster beyond kMaxCells.
  template <typename RegionType>
  Status begin(const RegionType& region, float tool_radius_m, float band_m) {
    if (!(tool_radius_m > 0.0f && tool_radius_m <= kMaxToolRadiusM) || !(band_m >= 0.0f)) {
      return Status::out_of_range;
    }
    const GridGeometry<float>& grid = region.grid();
    if (static_cast<std::size_t>(grid.columns) * static_cast<std::size_t>(grid.rows) > kMaxCells) {
      return Status::over_capacity;
    }
    const float step = std::fmax(grid.cell_m / static_cast<float>(kSamplesPerCell),
                                 2.0f * tool_radius_m / static_cast<float>(kSamplesAcrossTool));
    step_m_ = step;
    columns_ = static_cast<int>(std::ceil(static_cast<float>(grid.columns) * grid.cell_m / step));
    rows_ = static_cast<int>(std::ceil(static_cast<float>(grid.rows) * grid.cell_m / step));
    // (A half cell's samples: at most kSamplesPerCell² per cell, within kMaxSamples.)
    columns_ = std::min(columns_, grid.columns * kSamplesPerCell);
    rows_ = std::min(rows_, grid.rows * kSamplesPerCell);
    radius_m_ = tool_radius_m;
    grid_ = grid;
    wanted_.clear();
    wiped_.clear();
    wanted_count_ = 0;
    wiped_count_ = 0;
    for (int r = 0; r < rows_; ++r) {
      for (int c = 0; c < columns_; ++c) {
        const Point2<float> p = centre(c, r);
        if (!wanted(region, p, band_m)) {
          continue;
        }
        wanted_.set(index(c, r), true);
        ++wanted_count_;
      }
    }
    valid_ = true;
    return Status::ok;
  }

  /// The record no longer matches the table, the tool or the plan.
  void invalidate() { valid_ = false; }
  bool valid() const { return valid_; }

  /// The tool's disc at `tool` (table-plane metres) while it pressed: every sample it holds is
  /// wiped. Bounded: at most (kSamplesAcrossTool + 2)² samples tested.
  void mark(const Point2<float>& tool) {
    if (!valid_ || !std::isfinite(tool.x()) || !std::isfinite(tool.y())) {
      return;
    }
    const Point2<float> local = (tool - origin()) / step_m_;
    const float reach = radius_m_ / step_m_;
    if (!(local.x() > -reach && local.y() > -reach &&
          local.x() < static_cast<float>(columns_) + reach &&
          local.y() < static_cast<float>(rows_) + reach)) {
      return;  // off the record (and the casts below stay within int)
    }
    const int first_column = std::max(0, static_cast<int>(std::ceil(local.x() - reach - 0.5f)));
    const int last_column = std::min(columns_ - 1, static_cast<int>(local.x() + reach - 0.5f));
    const int first_row = std::max(0, static_cast<int>(std::ceil(local.y() - reach - 0.5f)));
    const int last_row = std::min(rows_ - 1, static_cast<int>(local.y() + reach - 0.5f));
    const float reach2 = reach * reach;
    for (int r = first_row; r <= last_row; ++r) {
      const float dy = static_cast<float>(r) + 0.5f - local.y();
      for (int c = first_column; c <= last_column; ++c) {
        const float dx = static_cast<float>(c) + 0.5f - local.x();
        const std::size_t at = index(c, r);
        if (dx * dx + dy * dy <= reach2 && !wiped_.test(at)) {
          wiped_.set(at, true);
          wiped_count_ += wanted_.test(at) ? 1u : 0u;
        }
      }
    }
  }

  std::size_t wanted_samples() const { return wanted_count_; }
  std::size_t missed_samples() const { return wanted_count_ - wiped_count_; }
  /// The wiped fraction of what is wanted (the board's swept coverage; 1 with nothing wanted).
  float swept_coverage() const {
    return wanted_count_ == 0
               ? 1.0f
               : static_cast<float>(wiped_count_) / static_cast<float>(wanted_count_);
  }
  float tool_radius_m() const { return radius_m_; }
  /// Whether the record was begun over this raster.
  bool of(const GridGeometry<float>& grid) const {
    return grid.origin_x == grid_.origin_x && grid.origin_y == grid_.origin_y &&
           grid.cell_m == grid_.cell_m && grid.columns == grid_.columns && grid.rows == grid_.rows;
  }
  float step_m() const { return step_m_; }

  /// Whether a wanted sample still missed lies in the raster cell (column, row) of the region
  /// begin() was given, or in one of its eight neighbours: a copy wipes a cell by its centre,
  /// so a sample missed off a cell's centre is planned for from every side.
  bool missed_near_cell(int column, int row) const {
    const float low_x = static_cast<float>(column - 1) * grid_.cell_m / step_m_;
    const float low_y = static_cast<float>(row - 1) * grid_.cell_m / step_m_;
    const float span = 3.0f * grid_.cell_m / step_m_;
    const int first_column = std::max(0, static_cast<int>(std::ceil(low_x - 0.5f)));
    const int last_column =
        std::min(columns_ - 1, static_cast<int>(std::ceil(low_x + span - 0.5f)) - 1);
    const int first_row = std::max(0, static_cast<int>(std::ceil(low_y - 0.5f)));
    const int last_row = std::min(rows_ - 1, static_cast<int>(std::ceil(low_y + span - 0.5f)) - 1);
    for (int r = first_row; r <= last_row; ++r) {
      for (int c = first_column; c <= last_column; ++c) {
        const std::size_t at = index(c, r);
        if (wanted_.test(at) && !wiped_.test(at)) {
          return true;
        }
      }
    }
    return false;
  }

 private:
  Point2<float> origin() const { return {grid_.origin_x, grid_.origin_y}; }
  std::size_t index(int column, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(columns_) +
           static_cast<std::size_t>(column);
  }
  Point2<float> centre(int column, int row) const {
    return origin() + step_m_ * Point2<float>(static_cast<float>(column) + 0.5f,
                                              static_cast<float>(row) + 0.5f);
  }
  // On the table, off every keep-out and its band, in a cell the arm reaches.
  template <typename RegionType>
  static bool wanted(const RegionType& region, const Point2<float>& p, float band_m) {
    const GridGeometry<float>& grid = region.grid();
    const auto column = static_cast<int>(std::floor((p.x() - grid.origin_x) / grid.cell_m));
    const auto row = static_cast<int>(std::floor((p.y() - grid.origin_y) / grid.cell_m));
    if (column < 0 || row < 0 || column >= grid.columns || row >= grid.rows ||
        region.cell(column, row) == CellClass::blocked || !region.outline().contains(p)) {
      return false;
    }
    for (const auto& keep_out : region.keep_outs()) {
      if (keep_out.path_within(std::span<const Point2<float>>(&p, 1), band_m)) {
        return false;
      }
    }
    return true;
  }

  CellBits<kMaxSamples> wanted_;
  CellBits<kMaxSamples> wiped_;
  float step_m_ = 1.0f;
  GridGeometry<float> grid_{0.0f, 0.0f, 1.0f, 0, 0};
  float radius_m_ = 0.0f;
  int columns_ = 0;
  int rows_ = 0;
  std::size_t wanted_count_ = 0;
  std::size_t wiped_count_ = 0;
  bool valid_ = false;
};

}  // namespace wiper::firmware
