# Boards: startup, linker layout and drivers behind the interface in board/include/board/board.hpp.
# WIPER_BOARD picks one folder; its board.cmake defines the target `wiper_board`.

add_library(wiper_board_interface INTERFACE)
target_include_directories(wiper_board_interface INTERFACE include)
target_link_libraries(wiper_board_interface INTERFACE wiper_hal)

# No-heap gate. Every allocator entry point is redirected to a __wrap_ symbol that is defined
# nowhere, so any allocation reachable in an image fails the link, naming the caller:
#   undefined reference to `__wrap_malloc'
# EIGEN_NO_MALLOC alone is an assertion that NDEBUG removes; this is a link-time guarantee.
set(WIPER_ALLOCATOR_SYMBOLS
  malloc free calloc realloc memalign aligned_alloc posix_memalign
  _malloc_r _free_r _calloc_r _realloc_r _memalign_r
  # operator new / new[] / delete / delete[] (size_t is unsigned int on AArch32), with the
  # sized, nothrow and align_val_t variants
  _Znwj _Znaj _ZdlPv _ZdaPv _ZdlPvj _ZdaPvj
  _ZnwjRKSt9nothrow_t _ZnajRKSt9nothrow_t _ZdlPvRKSt9nothrow_t _ZdaPvRKSt9nothrow_t
  _ZnwjSt11align_val_t _ZnajSt11align_val_t _ZdlPvSt11align_val_t _ZdaPvSt11align_val_t
  _ZdlPvjSt11align_val_t _ZdaPvjSt11align_val_t
  _ZnwjSt11align_val_tRKSt9nothrow_t _ZnajSt11align_val_tRKSt9nothrow_t
  _ZdlPvSt11align_val_tRKSt9nothrow_t _ZdaPvSt11align_val_tRKSt9nothrow_t)
add_library(wiper_no_heap INTERFACE)
foreach(symbol IN LISTS WIPER_ALLOCATOR_SYMBOLS)
  target_link_options(wiper_no_heap INTERFACE "LINKER:--wrap=${symbol}")
endforeach()

# The MPS2 boards share all code; each board folder adds its memory map, CPU and FPU.
function(wiper_add_mps2_board board_dir)
  if(NOT CMAKE_CROSSCOMPILING)
    message(FATAL_ERROR "${WIPER_BOARD} is a Cortex-M board: configure with a cross preset (m4, m7, m3)")
  endif()
  if(NOT WIPER_CPU STREQUAL WIPER_BOARD_CPU)
    message(FATAL_ERROR "Board ${WIPER_BOARD} has a ${WIPER_BOARD_CPU}, but WIPER_CPU is ${WIPER_CPU}")
  endif()
  set(common ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  add_library(wiper_board STATIC
    ${common}/cortex-m/startup.cpp
    ${common}/cortex-m/faults.cpp
    ${common}/cortex-m/mpu.cpp
    ${common}/cortex-m/runtime.cpp
    ${common}/cortex-m/semihosting.cpp
    ${common}/cortex-m/semihosting_console.cpp
    ${common}/cortex-m/systick.cpp
    ${common}/cortex-m/deferred.cpp
    ${common}/cortex-m/simulation_link.cpp
    ${common}/cmsdk/cmsdk_uart.cpp
    ${common}/mps2/mps2_board.cpp)
  target_include_directories(wiper_board PRIVATE ${common}/cortex-m ${common}/cmsdk)
  target_compile_definitions(wiper_board PRIVATE WIPER_BOARD_NAME="${WIPER_BOARD}"
    WIPER_BOARD_CPU_NAME="${WIPER_BOARD_CPU}" WIPER_BOARD_FPU="${WIPER_BOARD_FPU}")
  target_link_libraries(wiper_board PUBLIC wiper_board_interface PRIVATE wiper_warnings)
  target_link_options(wiper_board INTERFACE
    -T${board_dir}/memory.ld -L${common}/cortex-m)
  set_property(TARGET wiper_board APPEND PROPERTY INTERFACE_LINK_DEPENDS
    ${board_dir}/memory.ld ${common}/cortex-m/sections.ld)
endfunction()

if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${WIPER_BOARD}/board.cmake)
  message(FATAL_ERROR "No board '${WIPER_BOARD}': expected board/${WIPER_BOARD}/board.cmake")
endif()
include(${WIPER_BOARD}/board.cmake)

# A board QEMU emulates names its machine (WIPER_QEMU_MACHINE) in board.cmake, and ctest runs its
# images there. A board without one (real hardware) builds every image, and tests register only
# what needs no board to run on: WIPER_RUN_IN_QEMU tells them which.
set(WIPER_RUN_IN_QEMU FALSE)
if(CMAKE_CROSSCOMPILING AND WIPER_QEMU_MACHINE)
  set(WIPER_RUN_IN_QEMU TRUE)
endif()
set(WIPER_RUN_IN_QEMU ${WIPER_RUN_IN_QEMU} PARENT_SCOPE)

if(WIPER_RUN_IN_QEMU)
  # ctest runs every target executable inside QEMU; the exit status is the image's main() return
  # value, carried out by semihosting SYS_EXIT_EXTENDED. CMake appends the image after -kernel.
  find_program(WIPER_QEMU qemu-system-arm REQUIRED)
  set(WIPER_QEMU_ARGS
    -machine ${WIPER_QEMU_MACHINE} -cpu ${WIPER_QEMU_CPU} -nographic -monitor none
    -semihosting-config enable=on,target=native)
  set(WIPER_QEMU_ARGS ${WIPER_QEMU_ARGS} PARENT_SCOPE)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${WIPER_QEMU} ${WIPER_QEMU_ARGS} -serial none -kernel
      PARENT_SCOPE)
endif()

# Turns an executable into an image for the configured board: links the board, and on target the
# no-heap gate, a map file and a size report after every link. Target images are listed in the
# global property WIPER_IMAGES for the budget checks, unless NO_BUDGET is given.
function(wiper_image target)
  cmake_parse_arguments(arg "NO_BUDGET" "" "" ${ARGN})
  target_link_libraries(${target} PRIVATE wiper_board)
  if(CMAKE_CROSSCOMPILING)
    if(NOT arg_NO_BUDGET)
      set_property(GLOBAL APPEND PROPERTY WIPER_IMAGES ${target})
    endif()
    target_link_libraries(${target} PRIVATE wiper_no_heap)
    target_link_options(${target} PRIVATE "LINKER:-Map=$<TARGET_FILE:${target}>.map,--cref")
    add_custom_command(TARGET ${target} POST_BUILD
      COMMAND ${CMAKE_SIZE} $<TARGET_FILE:${target}>
      VERBATIM)
  endif()
endfunction()

if(WIPER_BOARD STREQUAL "stm32h743")
  add_subdirectory(stm32h743/bench_check)
endif()
