strata_add_library(io SOURCES
  src/g2o.cpp
  src/scene_graph_json.cpp
  src/scene_graph_dot.cpp)
target_link_libraries(strata_io PUBLIC strata::graph PRIVATE nlohmann_json::nlohmann_json)
