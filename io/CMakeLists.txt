strata_add_library(io SOURCES
  src/g2o.cpp)
target_link_libraries(strata_io PUBLIC strata::graph)
