# Tests of validation/convergence: the error-against-run-time study's loader, its analysis on
# synthetic curves with known inflections, the knee rule, the extrapolation fit, and the command.
add_executable(convergence_tests
  test_error_table.cpp
  test_sweep_study.cpp
)
target_include_directories(convergence_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/analysis)
target_link_libraries(convergence_tests PRIVATE vem_convergence GTest::gtest_main)
target_compile_definitions(convergence_tests PRIVATE VEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                     VEM_BINARY="$<TARGET_FILE:vem>")
add_dependencies(convergence_tests vem)
gtest_discover_tests(convergence_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
