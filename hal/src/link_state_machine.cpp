#include "hal/bus/link_state_machine.hpp"

namespace wiper::hal::bus {

const char* to_string(LinkState state) {
  switch (state) {
    case LinkState::init:
      return "init";
    case LinkState::monitoring:
      return "monitoring";
    case LinkState::armed:
      return "armed";
    case LinkState::active:
      return "active";
    case LinkState::hold:
      return "hold";
    case LinkState::fault:
      return "fault";
  }
  return "unknown";
}

}  // namespace wiper::hal::bus
