include(GoogleTest)

add_library(strata_test_support INTERFACE)
target_include_directories(strata_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(strata_test_support INTERFACE STRATA_DEFAULT_DATA_DIR="${STRATA_DATA_DIR}"
                                                          STRATA_FIXTURE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/fixtures")
target_link_libraries(strata_test_support INTERFACE GTest::gtest GTest::gtest_main)

# strata_add_test(NAME LABEL SOURCES ... LIBS ...): one GoogleTest executable, its tests registered with ctest.
# The executables of each label are also built by the target LABEL_tests (CI's sanitizer run builds unit_tests).
# FIXTURE: a ctest fixture its tests need (FIXTURES_REQUIRED). ONE_PROCESS: the executable is one ctest test, its
# GoogleTest cases run in one process, for cases that share one costly input (a static simulation), which ctest's
# one process per case would build once per case.
function(strata_add_test name label)
  cmake_parse_arguments(ARG "ONE_PROCESS" "FIXTURE" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  if(NOT TARGET ${label}_tests)
    add_custom_target(${label}_tests)
  endif()
  add_dependencies(${label}_tests ${name})
  target_link_libraries(${name} PRIVATE strata_test_support ${ARG_LIBS})
  strata_warnings(${name})
  if(ARG_ONE_PROCESS)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS ${label})
  elseif(ARG_FIXTURE)
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} FIXTURES_REQUIRED ${ARG_FIXTURE} DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

strata_add_test(core_tests unit
  SOURCES core/key_test.cpp core/so3_test.cpp core/se3_test.cpp core/pose2_test.cpp core/plane3_test.cpp
          core/random_test.cpp core/atomic_file_test.cpp core/enum_names_test.cpp
  LIBS strata::core)
strata_add_test(graph_tests unit
  SOURCES graph/factor_jacobian_test.cpp graph/factor_residual_test.cpp graph/information_test.cpp
          graph/factor_graph_test.cpp graph/initialization_test.cpp graph/pose_graph_optimizer_test.cpp
          graph/robust_pose_graph_test.cpp graph/certificate_test.cpp graph/linear_algebra_threads_test.cpp graph/pose_graph_reduction_test.cpp
          graph/scene_graph_test.cpp graph/local_optimizer_test.cpp
          graph/scalar_measurements_factor_test.cpp graph/optimizer_update_test.cpp graph/marginal_summary_test.cpp
          graph/linear_prior_factor_test.cpp
  LIBS strata::graph)
strata_add_test(io_tests unit
  SOURCES io/g2o_test.cpp io/scene_graph_json_test.cpp io/scene_graph_viewer_test.cpp
  LIBS strata::io)
strata_add_test(sim_tests unit
  SOURCES sim/scene_test.cpp sim/simulation_test.cpp sim/dataset_io_test.cpp sim/metrics_test.cpp sim/room_shape_test.cpp
    sim/floor_plans_test.cpp
  LIBS strata::sim)
# The people's cases share one simulated office with people (under the sanitizers, about 40 s to simulate).
strata_add_test(people_tests unit ONE_PROCESS SOURCES sim/people_test.cpp LIBS strata::sim)
strata_add_test(semantics_tests unit
  SOURCES semantics/plane_extractor_test.cpp semantics/object_association_test.cpp
  LIBS strata::semantics)
strata_add_test(place_tests unit
  SOURCES place/quantizer_test.cpp place/distance_kernel_test.cpp place/vocabulary_test.cpp place/binary_vocabulary_test.cpp place/bow_database_test.cpp
          place/metric_verification_test.cpp place/triangulation_test.cpp place/keypoint_neighbours_test.cpp
  LIBS strata::place)
strata_add_test(mapping_tests unit
  SOURCES mapping/mapper_test.cpp mapping/mapper_options_test.cpp mapping/room_detector_test.cpp
          mapping/feature_tracks_test.cpp mapping/loop_refinement_test.cpp mapping/loop_layer_test.cpp
          mapping/free_space_test.cpp mapping/room_use_test.cpp mapping/room_layer_test.cpp mapping/serial_worker_test.cpp
          mapping/person_sightings_test.cpp mapping/weighting_gain_test.cpp mapping/input_screen_test.cpp
          mapping/dynamic_evidence_test.cpp
  LIBS strata::mapping strata::eval strata::io)
# The loop closer's bundle adjustment and worker are internal to mapping/ (their headers are in mapping/src).
target_include_directories(mapping_tests PRIVATE ${PROJECT_SOURCE_DIR}/mapping/src)
# Whole runs of the mapper scored against the simulator's ground truth (strata::eval): label whole_run, so that
# the sanitizer runs in CI can leave them out (docs/testing.md).
strata_add_test(whole_run_tests whole_run
  SOURCES mapping/loop_closure_test.cpp mapping/loop_validation_test.cpp mapping/object_mapping_test.cpp
          mapping/scene_graph_mapping_test.cpp
          mapping/semantic_weight_mapping_test.cpp mapping/same_map_test.cpp mapping/sensor_faults_test.cpp
  LIBS strata::eval strata::io)
strata_add_test(data_tests data
  SOURCES data/certified_optimum_test.cpp data/g2o_round_trip_test.cpp data/robust_datasets_test.cpp
          data/sift_features_test.cpp
  LIBS strata::io strata::place)

# The command-line tool: exit status and messages on good and bad input, each a CMake script under cli/ driving
# strata: strata_add_cli_test(NAME LABEL SCRIPT WORK_DIR [-DVAR=VALUE...]).
function(strata_add_cli_test name label script work)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DSTRATA=$<TARGET_FILE:strata> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${work} ${ARGN}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/${script})
  set_tests_properties(${name} PROPERTIES LABELS ${label})
endfunction()

if(TARGET strata)
  add_dependencies(unit_tests strata)
  strata_add_cli_test(cli.optimize_synthetic_json unit optimize_cli_test.cmake cli)
  strata_add_cli_test(cli.simulate_small_render unit simulate_cli_test.cmake cli_sim)
  strata_add_cli_test(cli.run_small_loops whole_run run_cli_test.cmake cli_run)
  strata_add_cli_test(cli.loops_real_images data loops_cli_test.cmake cli_loops -DDATA=${STRATA_DATA_DIR})
  # The writers killed at several moments (SIGKILL): whole runs of strata, many times over.
  strata_add_test(kill_tests whole_run SOURCES cli/kill_test.cpp)
  target_compile_definitions(kill_tests PRIVATE STRATA_EXECUTABLE="$<TARGET_FILE:strata>")
  add_dependencies(kill_tests strata)
  # The viewer page in headless Chromium, of the map one whole run of the mapper writes (the fixture).
  set(viewer_map ${CMAKE_CURRENT_BINARY_DIR}/viewer_map)
  add_test(NAME viewer.map_small COMMAND $<TARGET_FILE:strata> run small -o ${viewer_map}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(viewer.map_small PROPERTIES LABELS whole_run FIXTURES_SETUP viewer_map)
  find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
  strata_add_test(viewer_browser_tests whole_run FIXTURE viewer_map SOURCES cli/viewer_browser_test.cpp
                  LIBS strata::io nlohmann_json::nlohmann_json ${OpenCV_LIBS})
  target_include_directories(viewer_browser_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(viewer_browser_tests PRIVATE STRATA_VIEWER_MAP="${viewer_map}")
endif()

# Installing Strata and building a small consumer project against the install tree.
add_test(NAME install.consumer_project
         COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBUILD_DIR=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install_check -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.consumer_project PROPERTIES LABELS install TIMEOUT 600)
