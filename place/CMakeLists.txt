strata_add_library(place SOURCES
  src/descriptors.cpp
  src/distance_kernel.cpp
  src/binary_descriptors.cpp
  src/knn_graph.cpp
  src/quantizer.cpp
  src/keypoint_neighbours.cpp
  src/batched_search.cpp
  src/vocabulary.cpp
  src/vocabulary_io.cpp
  src/bow_database.cpp
  src/geometric_verification.cpp
  src/loop_detector.cpp
  src/metric_verification.cpp
  src/triangulation.cpp
  src/image_folder.cpp
  src/image_features.cpp)
# OpenCV (SIFT, later RANSAC for geometric verification) only in the .cpp files.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs features2d calib3d)
target_link_libraries(strata_place PUBLIC strata::core PRIVATE ${OpenCV_LIBS})
target_include_directories(strata_place SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The SIMD kernels must round as the scalar code does (distance_kernel.cpp).
set_source_files_properties(src/distance_kernel.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
