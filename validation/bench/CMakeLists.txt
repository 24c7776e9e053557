# validation/bench: benchmark states and timing helpers for `vem bench`.
add_library(vem_bench STATIC
  bench_state.cpp
  state_file.cpp
  core_round_trip.cpp
  phase_times.cpp
  thread_traffic.cpp
  two_copies.cpp
  step_parts.cpp
)
target_include_directories(vem_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(vem_bench PUBLIC vem_protocol Threads::Threads)

# Microbenchmarks of the engine's kernels (Google Benchmark; run by hand, never in the tests).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(vem_microbench micro.cpp)
  target_link_libraries(vem_microbench PRIVATE vem_dem benchmark::benchmark)
  set_target_properties(vem_microbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
