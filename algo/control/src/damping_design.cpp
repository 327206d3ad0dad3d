// The host's explicit instances (algo/CMakeLists.txt) of what damping_design.hpp declares extern.
#include "algo/control/damping_design.hpp"

namespace wiper {

template class DampingDesign<float, 6>;
template class DampingDesign<double, 6>;

}  // namespace wiper
