add_executable(strata strata_main.cpp optimize_command.cpp simulate_command.cpp run_command.cpp)
target_link_libraries(strata PRIVATE strata::io strata::sim strata::mapping CLI11::CLI11 nlohmann_json::nlohmann_json)
strata_warnings(strata)
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
