if(ADRCERT_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_library(adrcert_cli_main OBJECT adrcert_main.cc)
  target_link_libraries(adrcert_cli_main PRIVATE adrcert::adrcert CLI11::CLI11 adrcert_warnings)
  add_executable(adrcert_cli $<TARGET_OBJECTS:adrcert_cli_main>)
  set_target_properties(adrcert_cli PROPERTIES OUTPUT_NAME adrcert)
  target_link_libraries(adrcert_cli PRIVATE adrcert::adrcert)
  if(ADRCERT_STATIC_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT ADRCERT_SANITIZE
     AND NOT ADRCERT_BUILD_FUZZ)
    # The static libstdc++ and libgcc, which save the start-up's relocations against them;
    # everything else is linked dynamically, as the packages ship it.
    target_link_options(adrcert_cli PRIVATE -static-libstdc++ -static-libgcc)
  endif()
  install(TARGETS adrcert_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(ADRCERT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The Python package (build/python/adrcert/); not under the sanitizers (the interpreter
# would need the runtime preloaded) or the fuzz build.
if(ADRCERT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
