# Short programs a new user copies from; each is built by `make test` and run as a smoke test.
function(strata_add_example name)
  add_executable(example_${name} ${name}.cpp)
  target_link_libraries(example_${name} PRIVATE strata::io)
  strata_warnings(example_${name})
  if(STRATA_BUILD_TESTS)
    add_test(NAME example.${name} COMMAND example_${name} ${ARGN})
    set_tests_properties(example.${name} PROPERTIES LABELS unit)
  endif()
endfunction()

strata_add_example(optimize_pose_graph)
strata_add_example(incremental_pose_graph)
