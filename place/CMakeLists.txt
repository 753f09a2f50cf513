strata_add_library(place SOURCES
  src/descriptors.cpp
  src/knn_graph.cpp
  src/quantizer.cpp)
target_link_libraries(strata_place PUBLIC strata::core)
