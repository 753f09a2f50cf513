# semantics/: planes, rooms, floors and objects from sensor data. PCL stays in the .cpp files.
# PCL's own package configuration pulls in VTK (and, on Debian, MPI) for every component; Strata needs none of
# that, so it finds PCL's headers and the few libraries it links by path, which also keeps them out of the
# exported targets' requirements.
find_path(STRATA_PCL_INCLUDE_DIR pcl/point_types.h PATH_SUFFIXES pcl-1.13 pcl-1.12 pcl-1.11 pcl-1.10 REQUIRED)
set(STRATA_PCL_LIBRARIES)
foreach(component common filters sample_consensus segmentation search kdtree octree)
  find_library(STRATA_PCL_${component} pcl_${component} REQUIRED)
  list(APPEND STRATA_PCL_LIBRARIES ${STRATA_PCL_${component}})
endforeach()

strata_add_library(semantics SOURCES
  src/plane_extractor.cpp
  src/object_clusters.cpp
  src/dirichlet_process_associator.cpp
  src/nearest_neighbour_associator.cpp)
target_link_libraries(strata_semantics PUBLIC strata::graph PRIVATE ${STRATA_PCL_LIBRARIES})
target_include_directories(strata_semantics SYSTEM PRIVATE ${STRATA_PCL_INCLUDE_DIR})
