# Tests of validation/studies and validation/reproduce: study files, law checks, drift checks.
add_executable(reproduce_tests
  test_laws.cpp
  test_studies.cpp
)
target_link_libraries(reproduce_tests PRIVATE vem_reproduce GTest::gtest_main)
target_compile_definitions(reproduce_tests PRIVATE VEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(reproduce_tests DISCOVERY_TIMEOUT 60)

