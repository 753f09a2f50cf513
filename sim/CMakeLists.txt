find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

strata_add_library(sim SOURCES
  src/scene_yaml.cpp
  src/builtin_scenes.cpp
  src/room_shape.cpp
  src/floor_plans.cpp
  src/world.cpp
  src/trajectory.cpp
  src/objects.cpp
  src/people.cpp
  src/person_schedule.cpp
  src/raycaster.cpp
  src/simulator.cpp
  src/dataset_io.cpp
  src/metrics.cpp
  src/render.cpp)
target_link_libraries(strata_sim PUBLIC strata::core PRIVATE yaml-cpp nlohmann_json::nlohmann_json PkgConfig::CAIRO)
