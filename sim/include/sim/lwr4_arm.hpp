#pragma once

#include "algo/control/lwr4_cell.hpp"
#include "algo/control/table_frame.hpp"
#include "algo/core/result.hpp"
#include "sim/simulated_arm.hpp"

namespace wiper::sim {

/// The cell's LWR4 (algo/control/lwr4_cell.hpp) simulated over `table`, at rest at `start`: the
/// start posture over the table's origin unless given. The errors of the model, of the start
/// posture (unreachable) and of SimulatedArm::create.
inline Result<SimulatedArm> simulated_lwr4(const TableFrame<double>& table,
                                           const SimulatedArm::Vector* start = nullptr,
                                           const SimulatedArmParameters& parameters = {}) {
  const Result<SimulatedArm::Dynamics> dynamics = Lwr4Cell<double>::dynamics();
  WIPER_TRY(dynamics.status());
  SimulatedArm::Vector q0;
  if (start != nullptr) {
    q0 = *start;
  } else {
    const Result<SimulatedArm::Vector> posture = Lwr4Cell<double>::start_posture(*dynamics, table);
    WIPER_TRY(posture.status());
    q0 = *posture;
  }
  return SimulatedArm::create(*dynamics, table.origin(), table.normal(), parameters, q0);
}

}  // namespace wiper::sim
