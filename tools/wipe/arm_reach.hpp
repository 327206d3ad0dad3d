#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "algo/control/lwr4_cell.hpp"
#include "algo/core/point2.hpp"

namespace wiper::tools {

/// The LWR4's reach on a table (horizontal, inclined or vertical), asked exactly as the board asks
/// it (Lwr4Cell::reach_check in float, the board's scalar): `wipe plan --arm lwr4` blocks the cells
/// beyond it and checks the plan's path, `wipe sim` checks the same path with it.
class ArmReach {
 public:
  /// The cell's arm with the table's origin at `origin` (base frame, metres) and its `normal`
  /// (Lwr4Cell::table_at's axes). Throws InputError if the arm model or the table frame cannot
  /// be made, or the arm cannot press at the origin with the tool normal to it.
  explicit ArmReach(const Eigen::Vector3d& origin,
                    const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ());

  /// ok, unreachable (beyond the arm, or too near a joint limit or a singularity), or
  /// non_finite_input, for table point p.
  Status at(const Point2<float>& p) const;

  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3d& normal() const { return normal_; }

  /// The origin of the table with `normal` that puts its plane point `centre` at the cell's
  /// default table origin, the middle of the band the LWR4 reaches with the tool down (on a
  /// horizontal table plane x = base −y, y = base x).
  static Eigen::Vector3d centring(const Eigen::Vector2d& centre,
                                  const Eigen::Vector3d& normal = Eigen::Vector3d::UnitZ());

  /// "(x, y)" to the millimetre, for the messages that name a point beyond reach.
  static std::string where(double x, double y);

  /// "X,Y,Z" in metres, finite, for option --`option`; throws UsageError otherwise.
  static Eigen::Vector3d parse_origin(const std::string& text, const std::string& option);

  /// "NX,NY,NZ", finite and not zero (any length), for option --`option`, normalised; throws
  /// UsageError otherwise.
  static Eigen::Vector3d parse_normal(const std::string& text, const std::string& option);

 private:
  Eigen::Vector3d origin_;
  Eigen::Vector3d normal_;
  std::optional<ReachCheck<float, 7>> reach_;
};

}  // namespace wiper::tools
