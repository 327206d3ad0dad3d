#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <vector>

namespace wiper::tools {

/// The share of a region's wipeable area that a tool swept. The region is sampled on a square
/// grid; a sample is wipeable if it lies on the table, off every keep-out and farther than
/// `keep_out_band_m` from them (the band the planner treats as best effort: one raster cell).
/// A stroke sweeps the convex hull of the tool points it touched the table at, grown by the
/// tool's radius: the footprint model the planner used, applied to measured motion.
class SweptCoverage {
 public:
  /// `region`: the plan's region JSON (outline + keep_out polygons, or a mask). Throws
  /// InputError for a region that cannot be read.
  SweptCoverage(const nlohmann::json& region, double keep_out_band_m, double resolution_m);

  /// Marks the samples within `grow_m` of the convex hull of `points` (at least 3 points, not
  /// collinear; fewer sweep only discs of `grow_m`).
  void add_stroke(const std::vector<Eigen::Vector2d>& points, double grow_m);

  /// Covered wipeable samples / wipeable samples.
  double coverage() const;
  std::size_t wipeable_samples() const { return wipeable_.size(); }

 private:
  void mark(const std::vector<Eigen::Vector2d>& hull, double grow_m);

  std::vector<Eigen::Vector2d> wipeable_;
  std::vector<unsigned char> covered_;
  double resolution_m_;
  Eigen::Vector2d low_ = Eigen::Vector2d::Zero();
  long columns_ = 0;
  long rows_ = 0;
  std::vector<long> index_;  // grid cell → wipeable sample or −1
};

}  // namespace wiper::tools
