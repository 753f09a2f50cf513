add_executable(strata strata_main.cpp optimize_command.cpp simulate_command.cpp run_command.cpp scores_json.cpp map_plan.cpp
                      place_commands.cpp)
target_link_libraries(strata PRIVATE strata::io strata::sim strata::mapping strata::place strata::eval CLI11::CLI11
                              nlohmann_json::nlohmann_json
                              PkgConfig::CAIRO)
strata_warnings(strata)
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
