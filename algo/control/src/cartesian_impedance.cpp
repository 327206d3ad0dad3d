// The host's explicit instances (algo/CMakeLists.txt) of what cartesian_impedance.hpp declares
// extern.
#include "algo/control/cartesian_impedance.hpp"

namespace wiper {

template class CartesianImpedanceController<float, 7>;
template class CartesianImpedanceController<double, 7>;

}  // namespace wiper
