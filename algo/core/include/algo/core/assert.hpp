#pragma once

// Assertions are for broken invariants (programmer errors), never for bad input: bad input is
// reported as a Status. The handler is provided by whoever links the code: a target board puts
// the arm in a safe state and exits non-zero; the host test runner fails the current test.

namespace wiper {

/// Called when an invariant does not hold. Must not return.
[[noreturn]] void assertion_failed(const char* expression, const char* file, int line);

}  // namespace wiper

#define WIPER_ASSERT(condition) \
  ((condition) ? static_cast<void>(0) : ::wiper::assertion_failed(#condition, __FILE__, __LINE__))
