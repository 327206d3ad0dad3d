// The host's explicit instances (algo/CMakeLists.txt) of what table_frame.hpp declares extern.
#include "algo/control/table_frame.hpp"

namespace wiper {

template class TableFrame<float>;
template class TableFrame<double>;

}  // namespace wiper
