strata_add_library(mapping SOURCES
  src/mapper.cpp
  src/mapper_options.cpp
  src/input_screen.cpp
  src/floor_layer.cpp
  src/plane_layer.cpp
  src/room_layer.cpp
  src/object_layer.cpp
  src/loop_layer.cpp
  src/landmark_layer.cpp
  src/room_detector.cpp
  src/free_space.cpp
  src/room_use.cpp
  src/feature_tracks.cpp
  src/loop_closer.cpp
  src/loop_verifier.cpp
  src/loop_refinement.cpp)
target_link_libraries(strata_mapping PUBLIC strata::semantics strata::graph strata::place)
# OpenCV's image processing (distance transform, contours) for the free-space rooms, in that .cpp only.
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
target_link_libraries(strata_mapping PRIVATE ${OpenCV_LIBS})
target_include_directories(strata_mapping SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The loop closer's verification worker (std::thread).
find_package(Threads REQUIRED)
target_link_libraries(strata_mapping PRIVATE Threads::Threads)
