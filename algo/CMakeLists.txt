# algo: allocation-free algorithms, templated on the scalar, in five modules (docs/architecture.md):
#
#   core → geometry → planner
#   core → geometry → control
#   core → primitives → control
#
# Each module is a library target with an include root of its own (algo/<module>/include), so
# `#include "algo/<module>/<file>.hpp"` resolves only in a target that links that module.
# Everything but core is header-only; on the host, control also compiles its heavy members (the
# damping design's eigensolver, IK, the table frame's rotation, the impedance law, the dynamics)
# once for float and double (algo/control/src/: explicit instances the headers declare extern
# under WIPER_ALGO_CONTROL_INSTANCES), which every user would otherwise compile again. The
# board builds keep it header-only: their code is what the size, stack and tick budgets measure.
# So do the fuzzers: the little of it they use compiles in their own sources (their whole
# build 40 s, against 2.4 min with the instances).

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
if(CMAKE_CROSSCOMPILING OR WIPER_FUZZ)
  wiper_algo_module(control geometry primitives)
else()
  add_library(wiper_algo_control STATIC
    control/src/arm_dynamics.cpp control/src/cartesian_impedance.cpp
    control/src/damping_design.cpp control/src/inverse_kinematics.cpp control/src/table_frame.cpp)
  target_include_directories(wiper_algo_control PUBLIC control/include)
  target_compile_definitions(wiper_algo_control PUBLIC WIPER_ALGO_CONTROL_INSTANCES)
  target_link_libraries(wiper_algo_control PUBLIC wiper_algo_geometry wiper_algo_primitives
                        PRIVATE wiper_warnings)
endif()
