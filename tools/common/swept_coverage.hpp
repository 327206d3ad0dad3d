#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

namespace wiper::tools {

/// The share of a region's wipeable area that a tool swept. The region is sampled on a square
/// grid; a sample is wipeable if it lies on the table, off every keep-out and farther than
/// `keep_out_band_m` from them (the band the planner treats as best effort: one raster cell).
/// Two ways to mark it: sweep() the tool's contact disc along its measured path (what was
/// really wiped), or add_stroke() the convex hull of a stroke's tool points grown by the tool's
/// radius (the paper's footprint model applied to measured motion, kept for comparison).
class SweptCoverage {
 public:
  /// A tool wipes where it presses with at least this share of the force set-point.
  static constexpr double kPressingShare = 0.2;
  /// The tool's contact radius where nothing gives one (wipe plan, wipe sim, the bench).
  static constexpr double kDefaultToolRadiusM = 0.02;

  /// `region`: the plan's region JSON (outline + keep_out polygons, or a mask). Throws
  /// InputError for a region that cannot be read.
  SweptCoverage(const nlohmann::json& region, double keep_out_band_m, double resolution_m);

  /// Marks the samples within `grow_m` of the convex hull of `points` (at least 3 points, not
  /// collinear; fewer sweep only discs of `grow_m`).
  void add_stroke(const std::vector<Eigen::Vector2d>& points, double grow_m);

  /// Marks the samples within `radius_m` of the segment from `from` to `to`: a contact disc
  /// sliding between two measured tool points (from = to: the disc alone).
  void sweep(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double radius_m);

  /// One measured sample of the tool at `at` pressing with `normal_force_n`: while it presses
  /// (kPressingShare of `set_point_n` or more, and more than 0) its disc of `radius_m` sweeps
  /// from the previous pressing sample; a sample that does not press ends the sweep.
  void press(const Eigen::Vector2d& at, double normal_force_n, double set_point_n, double radius_m);

  /// The least distance from the pressing tool's disc to a keep-out over every press()ed
  /// sample (negative: the disc reached into one); none for a region without keep-out polygons
  /// (a mask) or before the tool pressed.
  std::optional<double> keep_out_closest_m() const { return keep_out_closest_m_; }

  /// Covered wipeable samples / wipeable samples.
  double coverage() const;
  /// The wipeable area not covered (m²): samples × the sample's area.
  double missed_area_m2() const;
  std::size_t wipeable_samples() const { return wipeable_.size(); }

  /// The samples as a map (for the figures and the re-wipe): {"cell_m", "origin": [x, y] (the
  /// low corner of row 0, column 0), "rows": strings, row 0 first, one character a cell: '0'
  /// not wipeable, '1' covered, '2' missed}.
  nlohmann::json map() const;

 private:
  void mark(const std::vector<Eigen::Vector2d>& hull, double grow_m);

  std::vector<Eigen::Vector2d> wipeable_;
  std::vector<unsigned char> covered_;
  double resolution_m_;
  Eigen::Vector2d low_ = Eigen::Vector2d::Zero();
  long columns_ = 0;
  long rows_ = 0;
  std::vector<long> index_;                 // grid cell → wipeable sample or −1
  std::optional<Eigen::Vector2d> pressed_;  // the last pressing sample of press()
  std::vector<std::vector<Eigen::Vector2d>> keep_outs_;
  std::optional<double> keep_out_closest_m_;
};

}  // namespace wiper::tools
