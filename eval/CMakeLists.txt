# Mapping datasets and scoring the maps against their ground truth: for the CLI, the benches, the examples and the
# tests (the mapper itself never depends on sim/).
strata_add_library(eval SOURCES
  src/dataset_adapter.cpp
  src/mapper_run.cpp
  src/mapper_scores.cpp
  src/sensor_faults.cpp
  src/vocabularies.cpp
  src/weighting_gain.cpp)
target_link_libraries(strata_eval PUBLIC strata::mapping strata::sim)
