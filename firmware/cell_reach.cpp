// The cell's reach check on a surface frame (Lwr4Cell::reach_check), for init() and the
// commands that change the frame: its seed's inverse kinematics is setup work, built for size
// in a unit of its own (firmware/CMakeLists.txt).
#include "algo/control/lwr4_cell.hpp"
#include "application.hpp"

namespace wiper::firmware {

Result<TablePlanner::Reach> Application::cell_reach(const TableFrame<float>& table) {
  const Result<Lwr4Cell<float>::Dynamics> dynamics = Lwr4Cell<float>::dynamics();
  WIPER_TRY(dynamics.status());
  return Lwr4Cell<float>::reach_check(*dynamics, table);
}

}  // namespace wiper::firmware
