#include "arm_reach.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "command_line.hpp"

namespace wiper::tools {

ArmReach::ArmReach(const Eigen::Vector3d& origin, const Eigen::Vector3d& normal)
    : origin_(origin), normal_(normal.normalized()) {
  using Cell = Lwr4Cell<float>;
  const Result<Cell::Dynamics> dynamics = Cell::dynamics();
  if (!dynamics.ok()) {
    throw InputError("the LWR4 model: " + std::string(to_string(dynamics.status())));
  }
  const Result<TableFrame<float>> table =
      Cell::table_at(origin.cast<float>(), normal.cast<float>());
  if (!table.ok()) {
    throw InputError("the table frame at the table origin: " +
                     std::string(to_string(table.status())));
  }
  const Result<ReachCheck<float, 7>> reach = Cell::reach_check(*dynamics, *table);
  if (reach.status() == Status::unreachable) {
    throw InputError(
        "the LWR4 cannot hold the tool normal to the table at its origin (give "
        "another --table-origin or --table-normal)");
  }
  if (!reach.ok()) {
    throw InputError("the reach check: " + std::string(to_string(reach.status())));
  }
  reach_.emplace(reach.value());
}

Status ArmReach::at(const Point2<float>& p) const {
  ReachCheck<float, 7>::Reach found;
  return reach_->at(p, found);
}

Eigen::Vector3d ArmReach::centring(const Eigen::Vector2d& centre, const Eigen::Vector3d& normal) {
  const Eigen::Vector3d middle = Lwr4Cell<double>::default_table_origin();
  const TableFrame<double> axes = Lwr4Cell<double>::table_at(middle, normal).value();
  return middle - axes.u() * centre.x() - axes.v() * centre.y();
}

std::string ArmReach::where(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof text, "(%.3f, %.3f)", x, y);
  return text;
}

namespace {

// Three finite numbers "A,B,C"; none if the text is anything else.
std::optional<Eigen::Vector3d> parse_triple(const std::string& text) {
  std::array<double, 3> v{};
  char c1 = 0;
  char c2 = 0;
  std::istringstream in(text);
  if (!(in >> v[0] >> c1 >> v[1] >> c2 >> v[2]) || c1 != ',' || c2 != ',' || !in.eof() ||
      !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2])) {
    return std::nullopt;
  }
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

}  // namespace

Eigen::Vector3d ArmReach::parse_origin(const std::string& text, const std::string& option) {
  const std::optional<Eigen::Vector3d> origin = parse_triple(text);
  if (!origin) {
    throw UsageError("--" + option + " needs X,Y,Z in metres, got '" + text + "'");
  }
  return *origin;
}

Eigen::Vector3d ArmReach::parse_normal(const std::string& text, const std::string& option) {
  const std::optional<Eigen::Vector3d> normal = parse_triple(text);
  if (!normal || !(normal->norm() > 1e-9)) {
    throw UsageError("--" + option + " needs NX,NY,NZ, finite and not all zero, got '" + text +
                     "'");
  }
  return normal->normalized();
}

}  // namespace wiper::tools
