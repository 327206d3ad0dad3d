#pragma once

#include "algo/core/xorshift.hpp"

namespace wiper::test {

/// Tests draw from the same generator the planner uses.
using Xorshift32 = wiper::Xorshift32;

}  // namespace wiper::test
