strata_add_library(graph SOURCES
  src/variable.cpp
  src/information.cpp
  src/between_factor.cpp
  src/chordal_between_factor.cpp
  src/prior_factor.cpp
  src/pose_plane_factor.cpp
  src/pose_object_factor.cpp
  src/reprojection_factor.cpp
  src/keyframe_floor_factor.cpp
  src/scalar_measurements_factor.cpp
  src/room_planes_factor.cpp
  src/room_walls_factor.cpp
  src/floor_room_factor.cpp
  src/coplanar_factor.cpp
  src/relative_poses_factor.cpp
  src/gaussian_square_root.cpp
  src/linear_prior_factor.cpp
  src/marginal_summary.cpp
  src/point_linearity.cpp
  src/scene_graph.cpp
  src/room_footprint.cpp
  src/factor_graph.cpp
  src/ceres_adapter.cpp
  src/optimizer.cpp
  src/local_optimizer.cpp
  src/pose_graph_initialization.cpp
  src/sparse_cholesky.cpp
  src/pose_graph_optimizer.cpp
  src/pose_graph_gauss_newton.cpp
  src/robust_pose_graph.cpp
  src/pose_graph_reduction.cpp
  src/synthetic_pose_graph.cpp
  src/outlier_loops.cpp
  src/certificate.cpp
  src/linear_algebra_threads.cpp)
# Debian's Ceres links ATLAS's BLAS directly, which then serves CHOLMOD's supernodal factorization. Linking
# OpenBLAS first puts its BLAS ahead of ATLAS's in symbol resolution: sparse Cholesky on the 3-D benchmark graphs
# runs about 2x faster (docs/architecture.md). Optional: without OpenBLAS the build uses what Ceres brings.
find_library(STRATA_OPENBLAS NAMES openblas)
if(STRATA_OPENBLAS)
  target_link_libraries(strata_graph PRIVATE ${STRATA_OPENBLAS})
endif()
# CHOLMOD (SuiteSparse, which Ceres also uses) for the linear solves of the chordal initialization.
find_library(STRATA_CHOLMOD NAMES cholmod REQUIRED)
find_path(STRATA_CHOLMOD_INCLUDE cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
target_include_directories(strata_graph PRIVATE ${STRATA_CHOLMOD_INCLUDE})
target_link_libraries(strata_graph PRIVATE ${STRATA_CHOLMOD})
# CGAL (footprints: simple polygons, point in polygon, areas) is header-only and used in room_footprint.cpp alone.
find_package(CGAL REQUIRED)
target_link_libraries(strata_graph PUBLIC strata::core PRIVATE Ceres::ceres CGAL::CGAL)
