#include "arm_reach.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "command_line.hpp"

namespace wiper::tools {

ArmReach::ArmReach(const Eigen::Vector3d& origin) : origin_(origin) {
  using Cell = Lwr4Cell<float>;
  const Result<Cell::Dynamics> dynamics = Cell::dynamics();
  if (!dynamics.ok()) {
    throw InputError("the LWR4 model: " + std::string(to_string(dynamics.status())));
  }
  const Result<TableFrame<float>> table = Cell::table_at(origin.cast<float>());
  if (!table.ok()) {
    throw InputError("the table frame at the table origin: " +
                     std::string(to_string(table.status())));
  }
  const Result<ReachCheck<float, 7>> reach = Cell::reach_check(*dynamics, *table);
  if (!reach.ok()) {
    throw InputError("the reach check: " + std::string(to_string(reach.status())));
  }
  reach_.emplace(reach.value());
}

Status ArmReach::at(const Point2<float>& p) const {
  ReachCheck<float, 7>::Reach found;
  return reach_->at(p, found);
}

Eigen::Vector3d ArmReach::centring(const Eigen::Vector2d& centre) {
  return Lwr4Cell<double>::default_table_origin() - Eigen::Vector3d(0.0, -1.0, 0.0) * centre.x() -
         Eigen::Vector3d::UnitX() * centre.y();
}

std::string ArmReach::where(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.3f, %.3f)", x, y);
  return text;
}

Eigen::Vector3d ArmReach::parse_origin(const std::string& text, const std::string& option) {
  std::array<double, 3> v{};
  char c1 = 0;
  char c2 = 0;
  std::istringstream in(text);
  if (!(in >> v[0] >> c1 >> v[1] >> c2 >> v[2]) || c1 != ',' || c2 != ',' || !in.eof() ||
      !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    throw UsageError("--" + option + " needs X,Y,Z in metres, got '" + text + "'");
  }
  return {v[0], v[1], v[2]};
}

}  // namespace wiper::tools
