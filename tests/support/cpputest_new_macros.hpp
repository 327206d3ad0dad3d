#pragma once

// Force-included (-include) into every host test source. CppUTest's leak detector redefines
// `new` as a macro; headers that use placement new or class-level operator new break if they
// are first seen after it. So include them all here first, then turn the macro on.
// (CppUTest manual, "Resolving conflicts with STL"; GCC 12 + Eigen 3.4 break without this.)

#include "algo/core/eigen_config.hpp"  // eigen_assert before any Eigen header

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <CppUTest/MemoryLeakDetectorNewMacros.h>
