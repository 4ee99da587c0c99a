# The libFuzzer target (ADRCERT_BUILD_FUZZ=ON, clang only): see scripts/fuzz.sh.
add_executable(adrcert_scenario_fuzz scenario_fuzz.cc)
target_link_libraries(adrcert_scenario_fuzz PRIVATE adrcert::adrcert)
target_compile_options(adrcert_scenario_fuzz PRIVATE -fsanitize=fuzzer)
target_link_options(adrcert_scenario_fuzz PRIVATE -fsanitize=fuzzer)
