strata_add_library(place SOURCES
  src/descriptors.cpp
  src/knn_graph.cpp
  src/quantizer.cpp
  src/vocabulary.cpp
  src/vocabulary_io.cpp)
target_link_libraries(strata_place PUBLIC strata::core)
