# Mapper runs scored against sim ground truth, shared with bench/mapper (not installed: tools only).
add_library(strata_mapper_evaluation STATIC mapper_evaluation.cpp)
target_include_directories(strata_mapper_evaluation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(strata_mapper_evaluation PUBLIC strata::mapping strata::sim nlohmann_json::nlohmann_json)
strata_warnings(strata_mapper_evaluation)

add_executable(strata strata_main.cpp optimize_command.cpp simulate_command.cpp run_command.cpp map_plan.cpp
                      place_commands.cpp)
target_link_libraries(strata PRIVATE strata::io strata::sim strata::mapping strata::place strata_mapper_evaluation CLI11::CLI11
                              nlohmann_json::nlohmann_json
                              PkgConfig::CAIRO)
strata_warnings(strata)
install(TARGETS strata RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
