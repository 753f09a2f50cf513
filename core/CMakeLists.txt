strata_add_library(core SOURCES
  src/atomic_file.cpp
  src/errors.cpp
  src/key.cpp
  src/so3.cpp
  src/se3.cpp
  src/pose2.cpp
  src/plane3.cpp
  src/random.cpp
  src/peak_memory.cpp)
target_link_libraries(strata_core PUBLIC Eigen3::Eigen)
