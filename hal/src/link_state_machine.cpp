#include "hal/bus/link_state_machine.hpp"

#include "algo/core/enum_names.hpp"

namespace wiper::hal::bus {

const char* to_string(LinkState state) {
  static constexpr std::array<const char*, 6> kNames{"init",   "monitoring", "armed",
                                                     "active", "hold",       "fault"};
  static_assert(kNames.size() == static_cast<std::size_t>(LinkState::fault) + 1);
  return enum_name(state, kNames, "unknown");
}

}  // namespace wiper::hal::bus
