# A project outside Strata that uses an installed Strata.
cmake_minimum_required(VERSION 3.16)
project(StrataConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Strata REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE strata::graph)
