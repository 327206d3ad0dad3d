// The host's explicit instances (algo/CMakeLists.txt) of what arm_dynamics.hpp declares extern.
#include "algo/control/arm_dynamics.hpp"

namespace wiper {

template class ArmDynamics<float, 7>;
template class ArmDynamics<double, 7>;

}  // namespace wiper
