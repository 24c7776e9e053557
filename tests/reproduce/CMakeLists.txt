# Tests of validation/studies and validation/reproduce: study files, law checks, drift checks.
add_executable(reproduce_tests
  test_crossengine.cpp
  test_laws.cpp
  test_report.cpp
  test_snapshots.cpp
  test_studies.cpp
)
target_link_libraries(reproduce_tests PRIVATE vem_reproduce GTest::gtest_main)
target_compile_definitions(reproduce_tests PRIVATE VEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(reproduce_tests DISCOVERY_TIMEOUT 60)

# CI's reproduction check: the ci preset of Figs. 1 and 2 from scratch (its own cache): the three
# stages of Fig. 1, Eq. 7's exponent and Phi_T,i over Fig. 2's n sweep must hold, and no value may
# drift beyond 3 combined sigma from the committed reference.
add_test(NAME ReproducePaper.CiFigs1And2LawsAndDrift
         COMMAND ${CMAKE_COMMAND} -E env
                 $<TARGET_FILE:vem> reproduce-paper --preset ci --only fig1,fig2
                 --cache ${CMAKE_BINARY_DIR}/ci-reproduce/cache --out ${CMAKE_BINARY_DIR}/ci-reproduce/results
                 --reference ${CMAKE_SOURCE_DIR}/results/ci/values.json --check
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(ReproducePaper.CiFigs1And2LawsAndDrift PROPERTIES TIMEOUT 900 LABELS reproduce)
