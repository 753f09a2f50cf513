# strata_add_library(NAME SOURCES ... ) defines strata_NAME with the alias strata::NAME, public headers from
# NAME/include, our warning flags, and installation into the exported StrataTargets set.
function(strata_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES" ${ARGN})
  set(target strata_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(strata::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME strata_${name})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  strata_warnings(${target})
  if(STRATA_BUILD_FUZZERS)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link)  # the coverage libFuzzer is guided by
  endif()
  install(TARGETS ${target} EXPORT StrataTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

function(strata_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
endfunction()
