cmake_minimum_required(VERSION 3.25)
project(adrcert VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Certification of ADRC loops with first-order input dynamics")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Embedded with add_subdirectory/FetchContent, only the library is built by default.
option(ADRCERT_BUILD_CLI "Build the adrcert command-line program (needs CLI11)" ${PROJECT_IS_TOP_LEVEL})
option(ADRCERT_BUILD_TESTS "Build the GoogleTest suites (needs GTest, CSDP)" ${PROJECT_IS_TOP_LEVEL})
option(ADRCERT_BUILD_BENCHMARKS "Build the Google Benchmark programs (apps/bench)" ${PROJECT_IS_TOP_LEVEL})
option(ADRCERT_BUILD_PYTHON
  "Build the Python package build/python/adrcert/ (needs pybind11, python3-dev, numpy)"
  ${PROJECT_IS_TOP_LEVEL})
option(ADRCERT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(ADRCERT_STATIC_RUNTIME
  "Link the adrcert program with the static libstdc++ and libgcc (GCC; ~1.5 ms less start-up; off under the sanitizers)"
  ON)
option(ADRCERT_WITH_DSDP
  "Link DSDP (Debian libdsdp-dev), the optional second solver of the robust certificate's SDP, when it is found"
  ON)
option(ADRCERT_SANITIZE
  "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer, float-cast-overflow included (GCC leaves it out of 'undefined'); any finding aborts"
  OFF)
option(ADRCERT_BUILD_FUZZ
  "Build the libFuzzer target tests/fuzz (clang only; everything with ASan, UBSan and libFuzzer coverage, so the tests can run in the same tree)"
  OFF)
if(ADRCERT_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ADRCERT_BUILD_FUZZ needs clang (libFuzzer): configure with "
                        "CMAKE_CXX_COMPILER=clang++-16")
  endif()
  string(APPEND CMAKE_CXX_FLAGS
    " -fsanitize=fuzzer-no-link,address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " -fsanitize=address,undefined")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " -fsanitize=address,undefined")
endif()
if(ADRCERT_SANITIZE)
  set(ADRCERT_SANITIZER_FLAGS
    "-fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer")
  string(APPEND CMAKE_CXX_FLAGS " ${ADRCERT_SANITIZER_FLAGS}")
  string(APPEND CMAKE_EXE_LINKER_FLAGS " ${ADRCERT_SANITIZER_FLAGS}")
  string(APPEND CMAKE_SHARED_LINKER_FLAGS " ${ADRCERT_SANITIZER_FLAGS}")
endif()

if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endif()

add_library(adrcert_warnings INTERFACE)
target_compile_options(adrcert_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<BOOL:${ADRCERT_WARNINGS_AS_ERRORS}>:-Werror>)

add_subdirectory(lib)
if(ADRCERT_SANITIZE OR ADRCERT_BUILD_FUZZ)
  set(ADRCERT_BUILD_PYTHON OFF)
endif()
if(ADRCERT_BUILD_CLI OR ADRCERT_BUILD_BENCHMARKS OR ADRCERT_BUILD_TESTS OR ADRCERT_BUILD_PYTHON)
  add_subdirectory(apps)
endif()

if(ADRCERT_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(ADRCERT_BUILD_TESTS)
  if(NOT ADRCERT_BUILD_CLI)
    message(FATAL_ERROR "ADRCERT_BUILD_TESTS needs ADRCERT_BUILD_CLI (the CLI tests run it)")
  endif()
  enable_testing()
  add_subdirectory(tests)
endif()
