add_executable(adrcert_bench core_bench.cc)
target_link_libraries(adrcert_bench PRIVATE adrcert::adrcert benchmark::benchmark adrcert_warnings)
