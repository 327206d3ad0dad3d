cmake_minimum_required(VERSION 3.25)
project(wiper VERSION 0.1.0 DESCRIPTION "Learn, plan and wipe: firmware for a torque-controlled arm"
        LANGUAGES C CXX ASM)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 11)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

set(WIPER_BOARD "host" CACHE STRING "Board folder under board/ to build for")
option(WIPER_SANITIZE "Host build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WIPER_FUZZ "Host build of the libFuzzer fuzzers alone (clang; tests/fuzz)" OFF)
# scripts/test builds the host preset without them: host-sanitize runs every one (clang, ASan and
# UBSan) and the boards compile them with gcc, so the host's second build of them bought CI
# nothing but about three of its minutes.
option(WIPER_UNIT_TESTS "Build and register the CppUTest unit tests" ON)

# Nothing reads errno after a math call: let sqrt and friends compile to the instruction alone
# (no error-path call), on host and target alike.
add_compile_options(-fno-math-errno)
# No fused multiply-add contraction: the Cortex-M4F/M7 FPUs have VFMA, x86-64 without -mfma
# has none, and a plan must come out bit for bit the same on host and target.
add_compile_options(-ffp-contract=off)

# Warnings for the project's own code. Eigen and CppUTest come in as SYSTEM includes.
add_library(wiper_warnings INTERFACE)
target_compile_options(wiper_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wundef -Wcast-qual -Wpointer-arith -Wimplicit-fallthrough
  -Wnon-virtual-dtor -Wconversion -Wsign-conversion -Wdouble-promotion -Wnull-dereference
  -Wextra-semi -Werror
  # GCC's note that passing std::span by value changed ABI in GCC 7.1: nothing here mixes ABIs.
  $<$<BOOL:${CMAKE_CROSSCOMPILING}>:-Wno-psabi>)

# The host presets keep line tables only (-g1, CMakePresets.json): backtraces and gdb's lines,
# while full debug info makes the Eigen-heavy units (the control law, the simulated cell) build
# several times slower and in gigabytes of memory.
if(WIPER_SANITIZE)
  if(CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "WIPER_SANITIZE is a host option")
  endif()
  # The host-sanitize preset is clang at -O2 -g1 (line tables are what its reports need): gcc
  # at -O1 took 11 minutes of CI to build it, clang 6; at -O2 its tests run 1.6 times faster
  # than at -O1 (the planner's searches in the application tests) for the same build time.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# The fuzzers (tests/fuzz): clang's libFuzzer with AddressSanitizer and UndefinedBehaviorSanitizer
# on everything they link (fuzzer-no-link: coverage for the libraries, the fuzzers link the
# engine).
if(WIPER_FUZZ)
  if(CMAKE_CROSSCOMPILING OR NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WIPER_FUZZ is a host option for clang (the fuzz preset)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

# One set of Eigen settings for host and target (struct layout and checks must agree everywhere).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
add_library(wiper_eigen INTERFACE)
target_link_libraries(wiper_eigen INTERFACE Eigen3::Eigen)
get_target_property(wiper_eigen_include Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(wiper_eigen SYSTEM INTERFACE ${wiper_eigen_include})
target_compile_definitions(wiper_eigen INTERFACE
  EIGEN_MPL2_ONLY
  EIGEN_DONT_VECTORIZE          # same code and layout on host and Cortex-M
  EIGEN_MAX_ALIGN_BYTES=0       # no over-aligned members: host structs match target structs
  EIGEN_STACK_ALLOCATION_LIMIT=32768  # a fixed matrix above 32 KiB is a compile error
  $<IF:$<BOOL:${CMAKE_CROSSCOMPILING}>,EIGEN_NO_MALLOC,EIGEN_RUNTIME_NO_MALLOC>)
# eigen_assert must be defined before any Eigen header: force-include the project's definition.
target_compile_options(wiper_eigen INTERFACE
  "$<$<COMPILE_LANGUAGE:CXX>:-include${CMAKE_SOURCE_DIR}/algo/core/include/algo/core/eigen_config.hpp>")

add_subdirectory(algo)
add_subdirectory(hal)
if(WIPER_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
  return()
endif()
add_subdirectory(board)
add_subdirectory(firmware)
if(NOT CMAKE_CROSSCOMPILING)
  add_subdirectory(sim)
endif()
# The host tools and the examples in the host preset only (the tools' readers of outside input
# run under the sanitizers in the fuzz preset).
include(CTest)
if(NOT CMAKE_CROSSCOMPILING AND NOT WIPER_SANITIZE)
  add_subdirectory(tools)
  add_subdirectory(examples)
endif()

if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
