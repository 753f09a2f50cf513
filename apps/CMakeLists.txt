# The mapping module: the subcommands that need the simulator, the mapper and place recognition (and through them
# PCL, OpenCV ...), loaded by `strata` only when one of them runs (mapping_commands.h).
add_library(strata_mapping_commands MODULE mapping_commands.cpp simulate_command.cpp run_command.cpp scores_json.cpp
                                           map_plan.cpp place_commands.cpp view_command.cpp
                                           viewer_truth.cpp)
target_link_libraries(strata_mapping_commands PRIVATE strata::io strata::sim strata::mapping strata::place strata::eval
                                                      CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::CAIRO)
# Only the entry point is exported; the libraries linked in stay private to the module.
set_target_properties(strata_mapping_commands PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
strata_warnings(strata_mapping_commands)

add_executable(strata strata_main.cpp optimize_command.cpp command_line.cpp mapping_module_loader.cpp)
target_link_libraries(strata PRIVATE strata::io CLI11::CLI11 nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS})
file(RELATIVE_PATH STRATA_MODULE_RELATIVE_DIR ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/strata)
target_compile_definitions(strata PRIVATE STRATA_MODULE_RELATIVE_DIR="${STRATA_MODULE_RELATIVE_DIR}")
add_dependencies(strata strata_mapping_commands)
strata_warnings(strata)
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS strata_mapping_commands LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/strata)
