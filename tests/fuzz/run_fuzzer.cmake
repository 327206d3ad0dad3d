# One ctest fuzz run, the same every time: a fixed seed and count of executions from the
# committed corpus alone (what earlier runs found is wiped first, so it cannot change the run).
#   cmake -DFUZZER=exe -DRUNS=n -DCORPUS=dir -DSCRATCH=dir -DARTIFACTS=prefix -P run_fuzzer.cmake
file(REMOVE_RECURSE ${SCRATCH})
file(MAKE_DIRECTORY ${SCRATCH})
get_filename_component(artifact_dir ${ARTIFACTS} DIRECTORY)
file(MAKE_DIRECTORY ${artifact_dir})
execute_process(
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -print_final_stats=1 -artifact_prefix=${ARTIFACTS}
          ${SCRATCH} ${CORPUS}
  RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${FUZZER}: a finding (exit ${status}); the input is ${ARTIFACTS}*")
endif()
