# algo: allocation-free algorithms, templated on the scalar, in five modules (docs/architecture.md):
#
#   core → geometry → planner
#   core → geometry → control
#   core → primitives → control
#
# Each module is a library target with an include root of its own (algo/<module>/include), so
# `#include "algo/<module>/<file>.hpp"` resolves only in a target that links that module.
# Everything but core is header-only.

# Status, Result, StaticVector, the assertion, scalar and fixed-point math, the Eigen settings,
# the seeded random generator, the 2-D point: the vocabulary hal/ and board/ build on too.
add_library(wiper_algo_core STATIC core/src/status.cpp)
target_include_directories(wiper_algo_core PUBLIC core/include)
target_link_libraries(wiper_algo_core PUBLIC wiper_eigen PRIVATE wiper_warnings)

# wiper_algo_module(<name> <modules it uses>...): a header-only module.
function(wiper_algo_module name)
  add_library(wiper_algo_${name} INTERFACE)
  target_include_directories(wiper_algo_${name} INTERFACE ${name}/include)
  list(TRANSFORM ARGN PREPEND wiper_algo_)
  target_link_libraries(wiper_algo_${name} INTERFACE ${ARGN})
endfunction()

# Convex hulls and their simplification, polygons, the grid, the convex raster, footprints.
wiper_algo_module(geometry core)
# The paper's §II: both oscillators, the kernel model and its fit, period extraction, the
# transform H, the filter, the trajectory generator.
wiper_algo_module(primitives core)
# The paper's §III: the region, sprites, the coverage map and layout, annealing and the GA,
# transition routes, ordering, the wiping planner.
wiper_algo_module(planner geometry)
# The arm: chains, arm models, dynamics, the table frame, IK, reach, the impedance law and its
# damping, the torque limiter, the plan executor, the wiping controller.
wiper_algo_module(control geometry primitives)
