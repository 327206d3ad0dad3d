# Cross toolchain for bare-metal Cortex-M with Debian's gcc-arm-none-eabi (12.2.rel1) and newlib-nano.
#
# Pick the core with WIPER_CPU (cortex-m4f, cortex-m7, cortex-m3); its flags live in
# toolchain/cpu/<cpu>.cmake. The QEMU machine and memory map belong to the board, not here.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "")
set(CMAKE_NM arm-none-eabi-nm CACHE FILEPATH "")

# Compiler checks must not try to link a bare-metal executable (there is no startup yet).
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)
# try_compile re-reads this file in a fresh project: hand it the CPU choice.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES WIPER_CPU)

if(NOT WIPER_CPU)
  message(FATAL_ERROR "Set WIPER_CPU (cortex-m4f, cortex-m7 or cortex-m3), e.g. via a CMake preset")
endif()
set(wiper_cpu_file "${CMAKE_CURRENT_LIST_DIR}/cpu/${WIPER_CPU}.cmake")
if(NOT EXISTS "${wiper_cpu_file}")
  message(FATAL_ERROR "Unknown WIPER_CPU '${WIPER_CPU}': no ${wiper_cpu_file}")
endif()
include("${wiper_cpu_file}")  # sets WIPER_CPU_FLAGS and WIPER_CPU_HAS_FPU

# No exceptions, RTTI, unwind tables, atexit registration or guard variables on target.
set(wiper_target_cxx_flags
    "-fno-exceptions -fno-rtti -fno-unwind-tables -fno-use-cxa-atexit -fno-threadsafe-statics")
set(wiper_target_common_flags
    "${WIPER_CPU_FLAGS} -ffunction-sections -fdata-sections -fno-common -fstack-usage")

set(CMAKE_C_FLAGS_INIT "${wiper_target_common_flags}")
set(CMAKE_CXX_FLAGS_INIT "${wiper_target_common_flags} ${wiper_target_cxx_flags}")
set(CMAKE_ASM_FLAGS_INIT "${WIPER_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT
    "-nostartfiles --specs=nano.specs -Wl,--gc-sections -Wl,--print-memory-usage -Wl,--no-warn-rwx-segments")

set(CMAKE_EXECUTABLE_SUFFIX_C .elf)
set(CMAKE_EXECUTABLE_SUFFIX_CXX .elf)
set(CMAKE_EXECUTABLE_SUFFIX_ASM .elf)

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
