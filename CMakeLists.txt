cmake_minimum_required(VERSION 3.16)
project(Strata VERSION 0.1.0 LANGUAGES CXX)

# Release unless the user asks otherwise: `make run` measures real speed.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(STRATA_CCACHE ccache)
if(STRATA_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${STRATA_CCACHE})
endif()

option(STRATA_BUILD_TESTS "Build the tests" ON)
option(STRATA_BUILD_APPS "Build the strata command-line tool" ON)
option(STRATA_BUILD_BENCH "Build the benchmarks" ON)
option(STRATA_BUILD_EXAMPLES "Build the examples" ON)
option(STRATA_BUILD_PYTHON "Build the strata Python module (needs the apps: it shares their code)" ON)
# Checked builds (docs/testing.md): every target instrumented with sanitizers, and libFuzzer targets (clang).
set(STRATA_SANITIZE "" CACHE STRING "Sanitizers for every target, as -fsanitize= takes them (address,undefined or thread)")
option(STRATA_BUILD_FUZZERS "Build the libFuzzer targets under fuzz/ (clang; the libraries get its coverage)" OFF)
set(STRATA_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Default location of the shared datasets (overridden at run time by the STRATA_DATA_DIR variable)")

if(STRATA_SANITIZE)
  # Abort on the first report, so that a test or a fuzzer fails on it.
  add_compile_options(-fsanitize=${STRATA_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${STRATA_SANITIZE})
endif()
if(STRATA_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "STRATA_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

include(GNUInstallDirs)
include(cmake/StrataTarget.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.0 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

if(STRATA_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(core)
add_subdirectory(graph)
add_subdirectory(io)
add_subdirectory(sim)
add_subdirectory(semantics)
add_subdirectory(place)
add_subdirectory(mapping)
add_subdirectory(eval)

if(STRATA_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps)
  if(STRATA_BUILD_PYTHON AND NOT STRATA_SANITIZE AND NOT STRATA_BUILD_FUZZERS)
    add_subdirectory(python)
  endif()
endif()
if(STRATA_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(STRATA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(STRATA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(STRATA_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# Installation: headers, libraries and an exported package configuration for find_package(Strata).
include(CMakePackageConfigHelpers)
install(EXPORT StrataTargets NAMESPACE strata:: FILE StrataTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Strata)
configure_package_config_file(cmake/StrataConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/StrataConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Strata)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/StrataConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/StrataConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/StrataConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Strata)
