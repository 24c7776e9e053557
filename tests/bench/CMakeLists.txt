# Tests of validation/bench: the states the benchmarks time, and the traffic model.
add_executable(bench_tests test_tile_state.cpp test_thread_traffic.cpp test_phase_times.cpp test_state_file.cpp
                           test_bench_table.cpp)
target_link_libraries(bench_tests PRIVATE vem_bench GTest::gtest_main)
target_compile_definitions(bench_tests PRIVATE VEM_BINARY="$<TARGET_FILE:vem>")
add_dependencies(bench_tests vem)
gtest_discover_tests(bench_tests DISCOVERY_TIMEOUT 60)

# The core round trip measures the machine: two threads that must both run at once. Beside
# another test on a core (ctest -j) they take turns and a trip takes milliseconds, so it runs
# alone; so do the two copies stepped at once, and the team's step part by part (which measures
# the round trip before its runs).
add_executable(bench_timing_tests test_core_round_trip.cpp test_two_copies.cpp test_step_parts.cpp)
target_link_libraries(bench_timing_tests PRIVATE vem_bench GTest::gtest_main)
gtest_discover_tests(bench_timing_tests DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE)
