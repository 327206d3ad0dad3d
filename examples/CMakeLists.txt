# The numbered tutorial (README.md, "Examples"): short programs on the library's API, built by the
# host preset and run by ctest (label examples).
# Each links the module it uses, and the host board: it supplies the runtime the library calls
# into (the assertion handler).
foreach(example_and_module 1_learn_a_stroke:primitives 2_plan_a_region:planner
        3_generator_through_a_push:primitives)
  string(REPLACE ":" ";" pair ${example_and_module})
  list(GET pair 0 example)
  list(GET pair 1 module)
  add_executable(${example} ${example}.cpp)
  target_link_libraries(${example} PRIVATE wiper_algo_${module} wiper_board wiper_warnings)
  set_target_properties(${example} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/examples)
endforeach()
if(BUILD_TESTING)
  add_test(NAME examples.learn_a_stroke
    COMMAND 1_learn_a_stroke ${PROJECT_SOURCE_DIR}/tools/wipe/data/demo_stroke.csv)
  add_test(NAME examples.plan_a_region COMMAND 2_plan_a_region)
  add_test(NAME examples.generator_through_a_push COMMAND 3_generator_through_a_push)
  set_tests_properties(examples.learn_a_stroke examples.plan_a_region
    examples.generator_through_a_push PROPERTIES LABELS examples TIMEOUT 120)
  set_tests_properties(examples.learn_a_stroke PROPERTIES
    PASS_REGULAR_EXPRESSION "period 1\\.2[0-9]+ s from [0-9]+ cycles")
endif()
