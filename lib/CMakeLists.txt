include(GNUInstallDirs)

# Each dependency is found where it is used: the library needs Eigen (public), NLopt,
# nlohmann_json (public: io/report.h), Boost (Odeint) and Threads (private).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)
# DSDP (Debian libdsdp-dev, no pkg-config file) is an optional second solver of the robust
# certificate's SDP (analysis/robust_certificate.h, Solver::kDsdp), linked when found.
set(ADRCERT_HAVE_DSDP OFF)
if(ADRCERT_WITH_DSDP)
  find_path(DSDP_INCLUDE_DIR dsdp5.h PATH_SUFFIXES dsdp)
  find_library(DSDP_LIBRARY dsdp)
  if(DSDP_INCLUDE_DIR AND DSDP_LIBRARY)
    set(ADRCERT_HAVE_DSDP ON)
    message(STATUS "adrcert: DSDP found (${DSDP_LIBRARY}): Solver::kDsdp available")
  else()
    message(STATUS "adrcert: DSDP not found (Debian: libdsdp-dev): Solver::kDsdp reports "
                   "that it is not built in")
  endif()
endif()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.h.in
               ${CMAKE_CURRENT_BINARY_DIR}/include/adrcert/version.h @ONLY)

add_library(adrcert
  # model: plant, gains, disturbance and compensation models, certificate weights
  src/model/plant.cc
  src/model/gains.cc
  src/model/scaling.cc
  src/model/trajectory.cc
  src/model/loop_model.cc
  src/model/compensation.cc
  src/model/disturbance.cc
  src/model/certificate_weights.cc
  src/common/fields.cc
  src/model/scenario.cc
  src/model/uncertainty.cc
  # numerics: Lyapunov, spectra, definiteness, interval search, Newton steps
  src/numerics/lyapunov.cc
  src/numerics/positive_definite.cc
  src/numerics/spectral.cc
  src/numerics/interval_search.cc
  src/numerics/damped_newton.cc
  src/numerics/subplex.cc
  src/numerics/verified.cc
  src/numerics/enclosure.cc
  src/numerics/enclosed_exp.cc
  src/numerics/unit_circle_guardian.cc
  src/numerics/taylor_box.cc
  src/numerics/multi_taylor.cc
  src/numerics/run_control.cc
  src/numerics/sdp/barrier.cc
  src/numerics/sdp/dsdp.cc
  src/numerics/sdp/sdp.cc
  src/numerics/kyp.cc
  src/numerics/logdet_derivatives.cc
  src/numerics/hurwitz_crossings.cc
  src/numerics/common_lyapunov_refutation.cc
  # analysis: exact stability, certificates, bounds
  src/analysis/edge.cc
  src/analysis/error_dynamics.cc
  src/analysis/interconnection.cc
  src/common/outcome.cc
  src/analysis/robust_certificate.cc
  src/analysis/robust_certified_edge.cc
  src/analysis/robust_coordinates.cc
  src/analysis/robust_cover.cc
  src/analysis/robust_exact.cc
  src/analysis/robust_loop.cc
  src/analysis/exact_stability.cc
  src/analysis/sampled_loop.cc
  src/analysis/sampled_robust.cc src/analysis/sampled_robust_certificate.cc
  src/analysis/sampled_box.cc
  src/analysis/sampled_cover.cc
  src/analysis/numerical_warnings.cc
  src/analysis/certificate.cc
  src/analysis/paper_certificate.cc
  src/analysis/certificate_search.cc
  # the LMI problems (analysis/lmi/blocks.h)
  src/analysis/lmi/blocks.cc src/analysis/lmi/block_diagonal.cc src/analysis/lmi/optimized_edge.cc
  src/analysis/lmi/robust_edge.cc src/analysis/lmi/robust_margin.cc src/analysis/lmi/ellipsoid.cc
  src/analysis/certified_edge.cc
  src/analysis/lyapunov_bounds.cc
  src/analysis/peak_bound.cc
  src/analysis/value_bound.cc
  src/analysis/sampled_value_bound.cc
  # simulation
  src/simulation/simulation.cc
  src/simulation/continuous.cc
  src/simulation/sampled.cc
  # workflows: whole-scenario functions
  src/workflows/scenario_models.cc
  src/workflows/work_budget.cc
  src/workflows/certify.cc
  src/workflows/bandwidth.cc
  src/workflows/region.cc
  src/workflows/crosscheck.cc
  src/workflows/tune.cc
  # io: scenario JSON, reports
  src/io/json_fields.cc
  src/io/scenario_json.cc
  src/io/printable.cc
  src/io/report_common.cc
  src/io/certify_report.cc
  src/io/bandwidth_report.cc
  src/io/region_report.cc
  src/io/region_svg.cc
  src/io/simulate_report.cc
  src/io/crosscheck_report.cc
  src/io/tune_report.cc
)
add_library(adrcert::adrcert ALIAS adrcert)
set_target_properties(adrcert PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(adrcert
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(adrcert PUBLIC cxx_std_20)
target_link_libraries(adrcert
  PUBLIC Eigen3::Eigen
  # nlohmann_json is public: io/report.h declares the reports' JSON objects.
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE Threads::Threads Boost::headers NLopt::nlopt
          $<BUILD_INTERFACE:adrcert_warnings>)
if(ADRCERT_HAVE_DSDP)
  target_include_directories(adrcert PRIVATE ${DSDP_INCLUDE_DIR})
  target_link_libraries(adrcert PRIVATE ${DSDP_LIBRARY})
  set_source_files_properties(src/numerics/sdp/dsdp.cc PROPERTIES COMPILE_DEFINITIONS
    ADRCERT_HAVE_DSDP=1)
endif()

include(CMakePackageConfigHelpers)
install(TARGETS adrcert EXPORT adrcertTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/adrcert DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/adrcert/version.h
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/adrcert)
install(EXPORT adrcertTargets NAMESPACE adrcert::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adrcert)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/adrcertConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/adrcertConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adrcert)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/adrcertConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/adrcertConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/adrcertConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/adrcert)
