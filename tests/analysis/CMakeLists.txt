# Tests of validation/analysis: oracles on synthetic curves with known answers.
add_executable(analysis_tests
  test_beta.cpp
  test_bootstrap.cpp
  test_fits.cpp
  test_gsl_guard.cpp
  test_inflection.cpp
  test_inflection_coverage.cpp
  test_segmented_fit.cpp
)
target_include_directories(analysis_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(analysis_tests PRIVATE vem_analysis GTest::gtest_main)
gtest_discover_tests(analysis_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The Monte Carlo study behind the tables of docs/curve-analysis.md (not a test: run by hand,
# e.g. `analysis_coverage_study 0.005 0.9 0.1 9 200 200`).
add_executable(analysis_coverage_study coverage_study.cpp)
target_include_directories(analysis_coverage_study PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(analysis_coverage_study PRIVATE vem_analysis)
