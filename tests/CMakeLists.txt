include(GoogleTest)

# CSDP (Debian libsdp-dev) is the independent SDP solver the certificate search is
# cross-checked against; it is a test-only dependency.
find_library(CSDP_LIBRARY NAMES sdp REQUIRED)
find_path(CSDP_INCLUDE_DIR NAMES csdp/declarations.h REQUIRED)
find_package(LAPACK REQUIRED)

add_executable(adrcert_tests
  lyapunov_test.cc
  error_dynamics_test.cc
  exact_stability_test.cc
  interval_search_test.cc
  paper_certificate_test.cc
  positive_definite_test.cc
  scenario_test.cc
  certificate_search_test.cc
  region_map_test.cc
  csdp_crosscheck_test.cc
  trajectory_test.cc
  simulation_test.cc
  bounds_test.cc
  cli_test.cc
)
target_link_libraries(adrcert_tests PRIVATE adrcert::adrcert GTest::gtest_main
  nlohmann_json::nlohmann_json adrcert_warnings ${CSDP_LIBRARY} LAPACK::LAPACK)
target_include_directories(adrcert_tests PRIVATE ${CSDP_INCLUDE_DIR})
target_compile_definitions(adrcert_tests PRIVATE
  ADRCERT_CLI_PATH="$<TARGET_FILE:adrcert_cli>"
  ADRCERT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(adrcert_tests adrcert_cli)
gtest_discover_tests(adrcert_tests DISCOVERY_TIMEOUT 60)

# A downstream project finds the installed package with find_package(adrcert).
add_test(NAME consumer_find_package
  COMMAND ${CMAKE_COMMAND}
    -DADRCERT_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer-check
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
