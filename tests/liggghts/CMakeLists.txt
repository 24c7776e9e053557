# Tests of validation/liggghts: the scene -> LIGGGHTS translation, LIGGGHTS' masses, the
# deterministic same-state agreement, the statistical cross-check (the CI cross-check), MPI ranks
# and failure reporting. Tests that need LIGGGHTS skip (GTEST_SKIP) when `liggghts` is not on PATH.
add_executable(liggghts_tests
  test_deck.cpp
  test_masses.cpp
  test_same_state.cpp
  test_statistical.cpp
  test_failures.cpp
  test_log.cpp
)
target_link_libraries(liggghts_tests PRIVATE vem_liggghts GTest::gtest_main)
target_compile_definitions(liggghts_tests PRIVATE VEM_BINARY="$<TARGET_FILE:vem>"
                                                  VEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(liggghts_tests vem)
gtest_discover_tests(liggghts_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS liggghts)
