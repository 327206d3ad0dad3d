#pragma once

#include "hal/byte_transport.hpp"
#include "hal/console.hpp"
#include "hal/tick_source.hpp"

namespace wiper::firmware {

/// Power-on self-check: the control tick runs at its rate, statics were initialised, the
/// floating-point unit and Eigen compute a known answer, and the serial port takes bytes.
/// Prints one line per check to `console`; returns true when every check passed.
bool run_self_check(hal::Console& console, hal::TickSource& ticks, hal::ByteTransport& serial);

}  // namespace wiper::firmware
