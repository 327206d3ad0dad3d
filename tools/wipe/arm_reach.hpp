#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "algo/control/lwr4_cell.hpp"
#include "algo/core/point2.hpp"

namespace wiper::tools {

/// The LWR4's reach on a horizontal table, asked exactly as the board asks it
/// (Lwr4Cell::reach_check in float, the board's scalar): `wipe plan --arm lwr4` blocks the
/// cells beyond it and checks the plan's path, `wipe sim` checks the same path with it.
class ArmReach {
 public:
  /// The cell's arm with the table's origin at `origin` (base frame, metres). Throws
  /// InputError if the arm model or the table frame cannot be made.
  explicit ArmReach(const Eigen::Vector3d& origin);

  /// ok, unreachable (beyond the arm, or too near a joint limit or a singularity), or
  /// non_finite_input, for table point p.
  Status at(const Point2<float>& p) const;

  const Eigen::Vector3d& origin() const { return origin_; }

  /// The table origin that puts plane point `centre` at the cell's default table origin, the
  /// middle of the band the LWR4 reaches with the tool down (plane x = base −y, y = base x).
  static Eigen::Vector3d centring(const Eigen::Vector2d& centre);

  /// "(x, y)" to the millimetre, for the messages that name a point beyond reach.
  static std::string where(double x, double y);

  /// "X,Y,Z" in metres, finite, for option --`option`; throws UsageError otherwise.
  static Eigen::Vector3d parse_origin(const std::string& text, const std::string& option);

 private:
  Eigen::Vector3d origin_;
  std::optional<ReachCheck<float, 7>> reach_;
};

}  // namespace wiper::tools
