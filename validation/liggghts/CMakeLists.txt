# validation/liggghts: the LIGGGHTS cross-check (docs/liggghts.md): scene -> deck translation,
# running LIGGGHTS (1 or K MPI ranks), reading its dumps, the deterministic same-state comparison
# and the statistical comparison with its report.
add_library(vem_liggghts STATIC
  deck.cpp
  runner.cpp
  deterministic.cpp
  crosscheck.cpp
  report.cpp
)
target_include_directories(vem_liggghts PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_liggghts PUBLIC vem_protocol)
