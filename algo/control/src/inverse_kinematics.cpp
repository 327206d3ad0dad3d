// The host's explicit instances (algo/CMakeLists.txt) of what inverse_kinematics.hpp declares
// extern.
#include "algo/control/inverse_kinematics.hpp"

namespace wiper {

template struct InverseKinematics<float, 7>;
template struct InverseKinematics<double, 7>;

}  // namespace wiper
