#pragma once

// Force-included (-include) into every C++ unit that links wiper_eigen, before any Eigen header.
// Routes Eigen's internal checks to the project's assertion handler instead of newlib's assert,
// which would pull fiprintf and the heap into a target image. The Eigen defines themselves are
// set once, for host and target alike, in the top-level CMakeLists.txt (target wiper_eigen).

// Relative: this file is force-included by path, before any include root applies.
#include "assert.hpp"

#define eigen_assert(x) WIPER_ASSERT(x)
