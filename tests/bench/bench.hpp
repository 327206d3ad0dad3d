#pragma once

#include <cstdint>
#include <string_view>

#include "board/board.hpp"
#include "hal/console_stream.hpp"

namespace wiper::bench {

/// Keeps a value alive so the compiler cannot drop the work that made it.
template <typename T>
inline void keep(const T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

/// Runs `operation` `iterations` times and prints the mean cost per call as
/// "<name>: <ns> ns/op"; returns it. In QEMU under `-icount shift=0` (scripts/bench,
/// tests/perf) one ns is one instruction, so the figure reads as instructions per call.
template <typename Operation>
double measure(hal::ConsoleStream& out, std::string_view name, std::uint32_t iterations,
               Operation&& operation) {
  const std::uint64_t start = board::now_ns();
  for (std::uint32_t i = 0; i < iterations; ++i) {
    operation();
  }
  const std::uint64_t elapsed = board::now_ns() - start;
  const double per_call = static_cast<double>(elapsed) / static_cast<double>(iterations);
  out << name << ": " << hal::Decimal{per_call, 4} << " ns/op (" << iterations << " runs)\n";
  return per_call;
}

}  // namespace wiper::bench
