if(ADRCERT_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_executable(adrcert_cli adrcert_main.cc)
  set_target_properties(adrcert_cli PROPERTIES OUTPUT_NAME adrcert)
  target_link_libraries(adrcert_cli PRIVATE adrcert::adrcert CLI11::CLI11 adrcert_warnings)
  # Debian ships static archives of libstdc++ and libgcc but not of NLopt: those two are
  # linked in, which saves the start-up's relocations against them. DSDP (and LAPACK, BLAS
  # and gfortran behind it) is not linked at all: the library loads it on first use.
  if(ADRCERT_STATIC_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT ADRCERT_SANITIZE
     AND NOT ADRCERT_BUILD_FUZZ)
    target_link_options(adrcert_cli PRIVATE -static-libstdc++ -static-libgcc)
  endif()
  install(TARGETS adrcert_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(ADRCERT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# The Python module (build/python/adrcert*.so); not under the sanitizers (the interpreter
# would need the runtime preloaded) or the fuzz build.
if(ADRCERT_BUILD_PYTHON)
  add_subdirectory(python)
endif()
