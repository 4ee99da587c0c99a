cmake_minimum_required(VERSION 3.25)
project(adrcert VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Certification of ADRC loops with first-order input dynamics")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ADRCERT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ADRCERT_BUILD_BENCHMARKS "Build the Google Benchmark programs (apps/bench)" ON)
option(ADRCERT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)

add_library(adrcert_warnings INTERFACE)
target_compile_options(adrcert_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${ADRCERT_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(lib)
add_subdirectory(apps)

if(ADRCERT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
