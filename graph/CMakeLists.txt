strata_add_library(graph SOURCES
  src/variable.cpp
  src/information.cpp
  src/between_factor.cpp
  src/chordal_between_factor.cpp
  src/prior_factor.cpp
  src/factor_graph.cpp
  src/ceres_adapter.cpp
  src/optimizer.cpp
  src/pose_graph_initialization.cpp
  src/pose_graph_optimizer.cpp
  src/synthetic_pose_graph.cpp)
target_link_libraries(strata_graph PUBLIC strata::core PRIVATE Ceres::ceres)
