# The `strata` Python module (pybind11 and numpy from Debian), built into BUILD/python so that
# `PYTHONPATH=BUILD/python python3 -c "import strata"` works from the build tree, and installed into Debian's
# dist-packages folder under the install prefix.
# Debian's interpreter, the one Debian's numpy and pytest belong to, unless the user names another.
if(NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter the module is built for")
endif()
find_package(pybind11 2.6 CONFIG REQUIRED)

# NO_EXTRAS: no link-time optimization of the module (it links the whole mapping stack; LTO would take minutes).
pybind11_add_module(strata_python MODULE NO_EXTRAS module.cpp errors.cpp scene_graph_bindings.cpp
                    pose_graph_bindings.cpp mapping_bindings.cpp)
set_target_properties(strata_python PROPERTIES OUTPUT_NAME strata
                                               LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_compile_definitions(strata_python PRIVATE STRATA_VERSION="${PROJECT_VERSION}")
target_link_libraries(strata_python PRIVATE strata_cli_commands)
strata_warnings(strata_python)
install(TARGETS strata_python LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)

if(STRATA_BUILD_TESTS)
  add_test(NAME python.pytest
           COMMAND ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES LABELS python TIMEOUT 900
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;STRATA_EXECUTABLE=$<TARGET_FILE:strata>;STRATA_DATA_DIR=${STRATA_DATA_DIR}")
endif()

# The quickstart's commands, as written (paths under build/): only where the build is the README's build/.
if(STRATA_BUILD_TESTS AND PROJECT_BINARY_DIR STREQUAL "${PROJECT_SOURCE_DIR}/build")
  add_test(NAME docs.quickstart
           COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/docs/run_markdown.py
                   ${PROJECT_SOURCE_DIR}/docs/quickstart.md ${PROJECT_SOURCE_DIR} --skip "make test"
                   --python-path build/python)
  set_tests_properties(docs.quickstart PROPERTIES LABELS whole_run TIMEOUT 1200)
endif()
