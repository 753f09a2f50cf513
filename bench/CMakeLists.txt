# Benchmarks: programs that print measured figures (not timed tests).
add_executable(pgo pgo.cpp ceres_autodiff_baseline.cpp)
target_link_libraries(pgo PRIVATE strata::io Ceres::ceres)
target_include_directories(pgo PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(pgo PRIVATE STRATA_DEFAULT_DATA_DIR="${STRATA_DATA_DIR}")
strata_warnings(pgo)

if(STRATA_BUILD_TESTS)
  # Smoke test only: the smallest dataset, one repetition.
  add_test(NAME bench.pgo_smoke COMMAND pgo --only tinyGrid3D --repeat 1)
  set_tests_properties(bench.pgo_smoke PROPERTIES LABELS data SKIP_RETURN_CODE 77)
endif()

# Benches on the mapper and its scoring (strata::eval), each with a smoke test on the small building.
function(strata_add_mapper_bench name)
  add_executable(bench_${name} ${name}.cpp plot.cpp)
  set_target_properties(bench_${name} PROPERTIES OUTPUT_NAME ${name})
  target_link_libraries(bench_${name} PRIVATE strata::eval PkgConfig::CAIRO)
  strata_warnings(bench_${name})
  if(STRATA_BUILD_TESTS)
    add_test(NAME bench.${name}_smoke COMMAND bench_${name} --scene small)
    set_tests_properties(bench.${name}_smoke PROPERTIES LABELS unit)
  endif()
endfunction()
strata_add_mapper_bench(mapper)
strata_add_mapper_bench(objects)
if(STRATA_BUILD_TESTS)
  add_test(NAME bench.mapper_timeline_smoke
           COMMAND bench_mapper --timeline --scene small --png ${CMAKE_CURRENT_BINARY_DIR}/mapper_smoke)
  set_tests_properties(bench.mapper_timeline_smoke PROPERTIES LABELS unit)
endif()

# bench/rooms: the room layer over generated buildings; its smoke test maps one tiny building without loops.
add_executable(bench_rooms rooms.cpp plot.cpp)
set_target_properties(bench_rooms PROPERTIES OUTPUT_NAME rooms)
target_link_libraries(bench_rooms PRIVATE strata::eval PkgConfig::CAIRO)
strata_warnings(bench_rooms)
if(STRATA_BUILD_TESTS)
  add_test(NAME bench.rooms_smoke COMMAND bench_rooms --buildings 1 --tiny --noise 1 --loops off
                                          --png ${CMAKE_CURRENT_BINARY_DIR}/rooms_smoke.png)
  set_tests_properties(bench.rooms_smoke PROPERTIES LABELS unit)
endif()

# bench/dynamic: semantic weights against the oracle; its smoke test maps one tiny building in both modes.
add_executable(bench_dynamic dynamic.cpp plot.cpp)
set_target_properties(bench_dynamic PROPERTIES OUTPUT_NAME dynamic)
target_link_libraries(bench_dynamic PRIVATE strata::eval PkgConfig::CAIRO)
strata_warnings(bench_dynamic)
if(STRATA_BUILD_TESTS)
  add_test(NAME bench.dynamic_smoke COMMAND bench_dynamic --tiny --png ${CMAKE_CURRENT_BINARY_DIR}/dynamic_smoke.png)
  set_tests_properties(bench.dynamic_smoke PROPERTIES LABELS unit)
endif()

add_executable(quantize quantize.cpp ann_peers.cpp plot.cpp)
target_link_libraries(quantize PRIVATE strata::place)
# The peers: FLANN (C++ headers; only its core and LZ4, no HDF5 I/O) and hnswlib (header-only).
find_path(STRATA_FLANN_INCLUDE flann/flann.hpp REQUIRED)
find_path(STRATA_HNSWLIB_INCLUDE hnswlib/hnswlib.h REQUIRED)
find_library(STRATA_LZ4 NAMES lz4 REQUIRED)
target_include_directories(quantize SYSTEM PRIVATE ${STRATA_FLANN_INCLUDE} ${STRATA_HNSWLIB_INCLUDE})
target_link_libraries(quantize PRIVATE ${STRATA_LZ4} PkgConfig::CAIRO)
target_compile_definitions(quantize PRIVATE STRATA_DEFAULT_DATA_DIR="${STRATA_DATA_DIR}")
strata_warnings(quantize)
if(STRATA_BUILD_TESTS)
  add_test(NAME bench.quantize_smoke COMMAND quantize --k 10 --repeat 1 --words 500 --iterations 2
                                          --big-words 3000 --visp "" --queries 300 --quick
                                          --plots ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(bench.quantize_smoke PROPERTIES LABELS data SKIP_RETURN_CODE 77)
endif()

add_executable(sim_loops sim_loops.cpp)
target_link_libraries(sim_loops PRIVATE strata::eval)
strata_warnings(sim_loops)

# bench/robust: back ends against wrong loop closures on the shared datasets; the smoke test runs GNC and Huber on
# intel at one fraction and seed.
add_executable(bench_robust robust.cpp plot.cpp)
set_target_properties(bench_robust PROPERTIES OUTPUT_NAME robust)
target_link_libraries(bench_robust PRIVATE strata::io PkgConfig::CAIRO)
target_compile_definitions(bench_robust PRIVATE STRATA_DEFAULT_DATA_DIR="${STRATA_DATA_DIR}")
strata_warnings(bench_robust)
if(STRATA_BUILD_TESTS)
  add_test(NAME bench.robust_smoke COMMAND bench_robust --only intel --fractions 0.3 --seeds 1 --kinds random
                                           --methods huber,gnc --png ${CMAKE_CURRENT_BINARY_DIR}/robust_smoke)
  set_tests_properties(bench.robust_smoke PROPERTIES LABELS data SKIP_RETURN_CODE 77)
endif()

# bench/pgo_peers: whole-process `strata optimize` against g2o's command line (built outside the project and
# given with --g2o); no smoke test, since CI has no g2o.
add_executable(pgo_peers pgo_peers.cpp plot.cpp)
target_link_libraries(pgo_peers PRIVATE strata::io nlohmann_json::nlohmann_json PkgConfig::CAIRO)
target_compile_definitions(pgo_peers PRIVATE STRATA_DEFAULT_DATA_DIR="${STRATA_DATA_DIR}"
                                             STRATA_CLI_PATH="$<TARGET_FILE:strata>")
add_dependencies(pgo_peers strata)
strata_warnings(pgo_peers)
