if(ADRCERT_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_library(adrcert_cli_main OBJECT adrcert_main.cc)
  target_link_libraries(adrcert_cli_main PRIVATE adrcert::adrcert CLI11::CLI11 adrcert_warnings)
  add_executable(adrcert_cli $<TARGET_OBJECTS:adrcert_cli_main>)
  set_target_properties(adrcert_cli PROPERTIES OUTPUT_NAME adrcert)
  target_link_libraries(adrcert_cli PRIVATE adrcert::adrcert)
  if(ADRCERT_STATIC_CLI_ACTIVE)
    # Fully static (cmake/StaticCli.cmake), in two links: the first, unordered, is profiled
    # by callgrind on the usual jobs (scripts/hot_functions.sh, ~6 s), and the program is
    # linked again with the functions that ran laid out together, unused sections dropped.
    target_compile_options(adrcert_cli_main PRIVATE -ffunction-sections -fdata-sections)
    set(static_link -static -fuse-ld=lld -Wl,--gc-sections)
    add_executable(adrcert_cli_unordered $<TARGET_OBJECTS:adrcert_cli_main>)
    set_target_properties(adrcert_cli_unordered PROPERTIES
      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} ADRCERT_LINK_STATIC_NLOPT ON)
    target_link_libraries(adrcert_cli_unordered PRIVATE adrcert::adrcert)
    target_link_options(adrcert_cli_unordered PRIVATE ${static_link})
    add_dependencies(adrcert_cli_unordered adrcert_nlopt_static)
    set(order ${CMAKE_CURRENT_BINARY_DIR}/adrcert.order)
    add_custom_command(OUTPUT ${order}
      COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/hot_functions.sh
              $<TARGET_FILE:adrcert_cli_unordered> ${order}
      DEPENDS adrcert_cli_unordered ${PROJECT_SOURCE_DIR}/scripts/hot_functions.sh
      COMMENT "Profiling the adrcert program's hot functions (callgrind)" VERBATIM)
    add_custom_target(adrcert_cli_order DEPENDS ${order})
    set_target_properties(adrcert_cli PROPERTIES ADRCERT_LINK_STATIC_NLOPT ON LINK_DEPENDS ${order})
    target_link_options(adrcert_cli PRIVATE ${static_link} -Wl,--symbol-ordering-file=${order}
                                            -Wl,--no-warn-symbol-ordering)
    add_dependencies(adrcert_cli adrcert_cli_order adrcert_nlopt_static)
  elseif(ADRCERT_STATIC_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT ADRCERT_SANITIZE
         AND NOT ADRCERT_BUILD_FUZZ)
    # Otherwise the static libstdc++ and libgcc, which save the start-up's relocations
    # against them. DSDP (and LAPACK, BLAS and gfortran behind it) is not linked at all: the
    # library loads it on first use.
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
