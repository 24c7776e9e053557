# validation/convergence: error against run time - sweeps of one numerical knob at a time, their
# errors against the tightest setting, the knee, and the report (results/error-vs-runtime/).
add_library(vem_convergence STATIC
  error_report.cpp
  error_table.cpp
  sweep_study.cpp
)
target_include_directories(vem_convergence PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_convergence PUBLIC vem_studies vem_analysis)
