# libFuzzer targets, one per reader (docs/testing.md; scripts/fuzz.sh runs them). Configured by
# STRATA_BUILD_FUZZERS with clang, normally together with STRATA_SANITIZE=address,undefined.
add_library(strata_fuzz_support STATIC fuzz_support.cpp)
target_link_libraries(strata_fuzz_support PUBLIC strata::sim)
strata_warnings(strata_fuzz_support)

add_custom_target(fuzzers)

# strata_add_fuzzer(NAME SOURCE LIBS...): the executable strata_fuzz_NAME.
function(strata_add_fuzzer name source)
  add_executable(strata_fuzz_${name} ${source})
  target_link_libraries(strata_fuzz_${name} PRIVATE strata_fuzz_support ${ARGN})
  target_compile_options(strata_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(strata_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  strata_warnings(strata_fuzz_${name})
  add_dependencies(fuzzers strata_fuzz_${name})
endfunction()

strata_add_fuzzer(pose_graph pose_graph_fuzzer.cpp strata::io)
strata_add_fuzzer(scene scene_fuzzer.cpp strata::sim)
strata_add_fuzzer(scene_graph scene_graph_fuzzer.cpp strata::io)
strata_add_fuzzer(vocabulary vocabulary_fuzzer.cpp strata::place)
strata_add_fuzzer(descriptors descriptors_fuzzer.cpp strata::place)
# One target per file of a dataset, the rest of the dataset valid.
foreach(pair "info:dataset.json" "odometry:odometry.tum" "scan:scans/000000.ply" "features:features.bin"
             "detections:detections.jsonl" "truth:groundtruth/world.json")
  string(REPLACE ":" ";" parts ${pair})
  list(GET parts 0 part)
  list(GET parts 1 file)
  strata_add_fuzzer(dataset_${part} dataset_fuzzer.cpp strata::sim)
  target_compile_definitions(strata_fuzz_dataset_${part} PRIVATE STRATA_FUZZ_FILE="${file}")
endforeach()

add_executable(strata_fuzz_seeds make_seeds.cpp)
target_link_libraries(strata_fuzz_seeds PRIVATE strata_fuzz_support strata::io strata::place strata::graph)
target_include_directories(strata_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(strata_fuzz_seeds PRIVATE STRATA_FIXTURE_DIR="${PROJECT_SOURCE_DIR}/tests/fixtures")
strata_warnings(strata_fuzz_seeds)
add_dependencies(fuzzers strata_fuzz_seeds)
