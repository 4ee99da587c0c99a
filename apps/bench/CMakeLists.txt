add_executable(adrcert_bench core_bench.cc)
target_link_libraries(adrcert_bench PRIVATE adrcert::adrcert benchmark::benchmark adrcert_warnings)
add_executable(adrcert_search_bench search_bench.cc)
target_link_libraries(adrcert_search_bench PRIVATE adrcert::adrcert benchmark::benchmark adrcert_warnings)
