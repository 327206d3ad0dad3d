# Runs a command and checks how it ends: a ctest helper for tests whose point is that something
# fails in a specific way (a failing harness, a HardFault, a link refused by the no-heap gate).
#
#   cmake -DCOMMAND="prog|arg1|arg2" -DEXPECT_EXIT=<n|nonzero> -DEXPECT_OUTPUT_1=<regex>
#         [-DEXPECT_OUTPUT_2=<regex> ...] [-DINPUT=<file for stdin>] -P expect.cmake
#
# COMMAND's arguments are separated by '|' (a ';' would be split by ctest first).

string(REPLACE "|" ";" command "${COMMAND}")
if(DEFINED INPUT)
  set(input INPUT_FILE ${INPUT})
endif()
execute_process(COMMAND ${command} ${input} RESULT_VARIABLE exit_code OUTPUT_VARIABLE output
                ERROR_VARIABLE output TIMEOUT 300)
message("${output}")

if(EXPECT_EXIT STREQUAL "nonzero")
  if(exit_code EQUAL 0)
    message(FATAL_ERROR "expected a non-zero exit, got 0")
  endif()
elseif(NOT exit_code STREQUAL "${EXPECT_EXIT}")
  message(FATAL_ERROR "expected exit ${EXPECT_EXIT}, got '${exit_code}'")
endif()

foreach(i RANGE 1 9)
  if(DEFINED EXPECT_OUTPUT_${i})
    if(NOT output MATCHES "${EXPECT_OUTPUT_${i}}")
      message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT_${i}}'")
    endif()
  endif()
endforeach()
message("as expected: exit ${exit_code}, output matched")
