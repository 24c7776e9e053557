# validation/: analysis of curves, fits against the paper, the LIGGGHTS cross-check, and the
# `vem` binary (the top of the dependency graph: it sees the engine and the validation layer).
add_subdirectory(analysis)
add_subdirectory(liggghts)
add_subdirectory(studies)
add_subdirectory(bench)
add_subdirectory(reproduce)
add_subdirectory(convergence)

add_executable(vem
  cli/main.cpp
  cli/command_study.cpp
  cli/command_campaign.cpp
  cli/command_bench.cpp
  cli/command_reproduce.cpp
  cli/command_crosscheck.cpp
  cli/command_error_vs_runtime.cpp
)
target_include_directories(vem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(vem PRIVATE vem_cli_engine vem_studies vem_bench vem_reproduce vem_liggghts vem_convergence)
set_target_properties(vem PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
