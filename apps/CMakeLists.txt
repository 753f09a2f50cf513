# The subcommands that need the simulator, the mapper and place recognition (and through them PCL, OpenCV ...):
# compiled once into strata_cli_commands, which both the mapping module that `strata` loads only when one of them
# runs (mapping_commands.h) and the Python module (python/) link, so that both give the same figures.
add_library(strata_cli_commands STATIC simulate_command.cpp run_command.cpp scores_json.cpp map_plan.cpp
                                       place_commands.cpp view_command.cpp viewer_truth.cpp)
set_target_properties(strata_cli_commands PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                                                     VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(strata_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_cli_commands PUBLIC strata::io strata::sim strata::mapping strata::place strata::eval
                                                 CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE PkgConfig::CAIRO)
strata_warnings(strata_cli_commands)

add_library(strata_mapping_commands MODULE mapping_commands.cpp)
target_link_libraries(strata_mapping_commands PRIVATE strata_cli_commands)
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
