# Tests of validation/bench: the states the benchmarks time.
add_executable(bench_tests test_tile_state.cpp test_core_round_trip.cpp test_thread_traffic.cpp)
target_link_libraries(bench_tests PRIVATE vem_bench GTest::gtest_main)
gtest_discover_tests(bench_tests DISCOVERY_TIMEOUT 60)
