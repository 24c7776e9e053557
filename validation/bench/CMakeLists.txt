# validation/bench: benchmark states and timing helpers for `vem bench`.
add_library(vem_bench STATIC
  bench_state.cpp
)
target_include_directories(vem_bench PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_bench PUBLIC vem_protocol)
