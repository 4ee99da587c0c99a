include(GNUInstallDirs)
add_library(adrcert
  src/plant.cc
  src/gains.cc
  src/scaling.cc
  src/error_dynamics.cc
  src/interconnection.cc
  src/lyapunov.cc
  src/positive_definite.cc
  src/spectral.cc
  src/interval_search.cc
  src/exact_stability.cc
  src/paper_certificate.cc
  src/certificate_search.cc
  src/region_map.cc
  src/trajectory.cc
  src/loop_model.cc
  src/simulation.cc
  src/lyapunov_bounds.cc
  src/peak_bound.cc
  src/crosscheck.cc
  src/scenario.cc
  src/analysis.cc
  src/report.cc
)
add_library(adrcert::adrcert ALIAS adrcert)
target_include_directories(adrcert PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(adrcert PUBLIC cxx_std_20)
target_link_libraries(adrcert
  PUBLIC Eigen3::Eigen
  PRIVATE NLopt::nlopt nlohmann_json::nlohmann_json Threads::Threads Boost::headers $<BUILD_INTERFACE:adrcert_warnings>)

include(CMakePackageConfigHelpers)
install(TARGETS adrcert EXPORT adrcertTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/adrcert DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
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
