strata_add_library(mapping SOURCES
  src/mapper.cpp
  src/mapper_options.cpp
  src/floor_layer.cpp
  src/plane_layer.cpp
  src/room_layer.cpp
  src/object_layer.cpp
  src/loop_layer.cpp
  src/landmark_layer.cpp
  src/room_detector.cpp
  src/feature_tracks.cpp
  src/loop_closer.cpp
  src/loop_refinement.cpp)
target_link_libraries(strata_mapping PUBLIC strata::semantics strata::graph strata::place)
