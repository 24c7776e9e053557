# Tests of engine/dem: physics against analytic results and independent oracles.
add_executable(engine_tests
  test_smoke.cpp
)
target_link_libraries(engine_tests PRIVATE vem_dem GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
