find_package(GTest REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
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
  certified_edge_test.cc
  robust_edge_test.cc
  kyp_test.cc
  lmi_barrier_test.cc
  region_map_test.cc
  csdp_crosscheck_test.cc
  trajectory_test.cc
  simulation_test.cc
  bounds_test.cc
  cli_test.cc
  certificate_test.cc
  umbrella_test.cc
  verified_stability_test.cc
  run_control_test.cc
  hostile_input_test.cc
  sampled_loop_test.cc
  sampled_proof_test.cc
  unit_circle_guardian_test.cc
  value_bound_test.cc
  sampled_value_bound_test.cc
  robust_test.cc
  robust_proof_test.cc
  modal_axes_test.cc
  common_lyapunov_test.cc
)
target_link_libraries(adrcert_tests PRIVATE adrcert::adrcert GTest::gtest_main
  nlohmann_json::nlohmann_json adrcert_warnings ${CSDP_LIBRARY} LAPACK::LAPACK)
# lib/src: kyp_test.cc and lmi_barrier_test.cc read internal headers (numerics/).
target_include_directories(adrcert_tests PRIVATE ${CSDP_INCLUDE_DIR} ${PROJECT_SOURCE_DIR}/lib/src)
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
    # The consumer is built as this build is (compiler, sanitizer flags), or it cannot link.
    -DCONSUMER_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    "-DCONSUMER_CXX_FLAGS=${CMAKE_CXX_FLAGS}"
    "-DCONSUMER_LINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)


# The long random sweeps carry the label "slow" (each runs for seconds in Release and
# tens of seconds to minutes under the sanitizers): a quick loop and CI's sanitizer run
# take `ctest -LE slow`; the README's test command runs all.
# The labels are set after gtest_discover_tests' own include file has defined the tests.
set(ADRCERT_SLOW_TESTS
  Bounds.PredictionsHoldOverRandomCertifiedScenarios
  CertificateSearch.NeverCertifiesAnUnstableLoop
  CertifiedEdge.AgreesWithTheBisectionOnRandomPlants
  CertifiedEdge.AnEndShortOfTheEdgeMovesUpToIt
  RobustEdge.CoupledAxesBisectTheInterval
  RobustEdge.AgreesWithTheScanOnRandomBoxes
  ValueBound.SoundOverRandomFrictionScenarios
  SampledValueBound.SoundOverRandomSampledScenarios
  RobustCertificate.NeverCertifiesAFalseBox
  RobustCertificate.ParameterDependentRowIsSound
  RobustCertificate.ReferenceFiguresOfTheWrittenTheory
  RobustCertificate.ParameterDependentRowClosesTheLagGap
  RobustExact.EdgesMatchDenseSampling
  RobustCertificate.BarrierAndDsdpAgree
  RobustCertificate.ContainsTheOptimizedBlockDiagonalSet
  RobustProof.ProvedOmegaSetsHoldAtFiftyDigits
  RobustProof.StableBoxesAreStableAtEveryGridPointAtFiftyDigits
  RobustExactByBisection.EqualsTheScanOnNestedBoxes
  Cli.CertifyCertifiesWhereTheRobustCertifiedSetSays
  Cli.BandwidthSaysWhenTheExactEndIsNotLocated
  RobustEdge.AlikeCoupledAxesTakeTheOneAxisEdge
  RobustExactFromNominal.EqualsTheSearchedSet
  CertificateSearch.NeverBelowThePaperIdentityMargin
  ModalAxes.TheBlockDiagonalCertificateIsTheWorstAxisLifted
  ModalAxes.ProvedSetsOfTwoToEightCoupledAxesHoldAtFiftyDigits
  # 11–40 s each under the sanitizers (what they exercise, lighter tests run there too)
  ExactStability.FourCoupledAxesAreDecidedByCrossings
  SampledProof.IntervalEndsAgreeWithHundredDigitTruth
  RegionMap.OneSdpPerRowAgreesWithThePointMargins
  RobustProof.InteriorLagBandsAreNeverStable
  SampledLoop.SimulatorIsBoundedBelowAndDivergesAboveTheSampledOmegaMax
  CertificateSearch.OptimumIsStationary
  Cli.TuneJsonAndBadInput
  SampledProof.CoveredIntervalsHoldAtHundredDigits
  ValueBound.EllipsoidIsNeverBelowTheL1BoundForOneVertex
  Kyp.SupremumEqualsADenseSweep
  Bounds.TuneImprovesOnTheStart
  VerifyHurwitz.IntervalEndsBracketTheTruth
  RobustProof.ADecidingCoveringReachesTheFullCoveringsVerdict
  ModalAxes.TheExistenceTestPerAxisAgreesWithTheWholeOne
  # the sampled box's campaigns (its zero-width, switched-loop and CLI tests run there)
  SampledRobust.CampaignAgreesWithHundredDigitTruth
  SampledRobust.FrictionBoxesAgreeWithHundredDigitTruth
  SampledRobust.OmegaMaxApproachesTheContinuousOneAsTheRateGrows
  SampledRobustCertificate.DecreaseHoldsAtHundredDigits
  # 160–200 s each under the sanitizers: the budget cuts that run a workflow at ~40 polls
  # (the lighter cut tests run there), and the whole 9-axis SDP and existence test
  RunControl.BandwidthCutsTheRobustProofShortAndSaysSo
  RunControl.CertifyRobustStagesCutAtEveryPollKeepOnlyWhatTheyVerified
  RunControl.BandwidthCertifiedSetCutAtEveryPollLiesInsideTheFullSet
  ModalAxes.TheEdgeBeyondEightAxesIsTheSmallestLagsEdge)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake
  "set_tests_properties(${ADRCERT_SLOW_TESTS} PROPERTIES LABELS slow)\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/slow_labels.cmake)

# A library-only build needs neither CLI11, Google Benchmark, GoogleTest nor CSDP:
# configure the project with those packages disabled.
add_test(NAME library_only_configure
  COMMAND ${CMAKE_COMMAND} -S ${PROJECT_SOURCE_DIR} -B ${CMAKE_CURRENT_BINARY_DIR}/library-only
    -DADRCERT_BUILD_CLI=OFF -DADRCERT_BUILD_TESTS=OFF -DADRCERT_BUILD_BENCHMARKS=OFF
    -DADRCERT_BUILD_PYTHON=OFF -DCMAKE_DISABLE_FIND_PACKAGE_pybind11=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=ON -DCMAKE_DISABLE_FIND_PACKAGE_benchmark=ON
    -DCMAKE_DISABLE_FIND_PACKAGE_GTest=ON -DCMAKE_DISABLE_FIND_PACKAGE_LAPACK=ON)

# The Python module's tests (pytest, tests/python): the module against the CLI, its
# validation and shapes; the parallel ones (a 2-worker dask LocalCluster, two threads) run
# alone, since they use both cores; the documents against the program (test_docs.py); the
# certification report rendered in headless Chromium (test_report.py); pip and cmake
# --install (test_install.py).
if(TARGET adrcert_python)
  set(ADRCERT_PYTEST_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "ADRCERT_CLI=$<TARGET_FILE:adrcert_cli>"
    "ADRCERT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    "ADRCERT_BUILD_DIR=${PROJECT_BINARY_DIR}"
    # Chromium and mypy are installed by scripts/bootstrap.sh: under ctest their tests run.
    "ADRCERT_REQUIRE_TOOLS=1")
  foreach(suite module parallel docs report install)
    add_test(NAME python_${suite}
      COMMAND ${ADRCERT_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
              ${CMAKE_CURRENT_SOURCE_DIR}/python/test_${suite}.py
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_${suite} PROPERTIES ENVIRONMENT "${ADRCERT_PYTEST_ENV}")
  endforeach()
  set_tests_properties(python_parallel PROPERTIES RUN_SERIAL TRUE)
endif()
