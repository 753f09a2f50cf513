strata_add_library(mapping SOURCES
  src/mapper.cpp
  src/mapper_rooms.cpp
  src/mapper_merge.cpp
  src/mapper_objects.cpp
  src/mapper_landmarks.cpp
  src/room_detector.cpp
  src/feature_tracks.cpp
  src/loop_closer.cpp
  src/loop_refinement.cpp)
target_link_libraries(strata_mapping PUBLIC strata::semantics strata::graph strata::place)
