# validation/reproduce: from the studies' runs to the paper's figures, the comparison with the
# published values and laws, and REPORT.md.
add_library(vem_reproduce STATIC
  crossengine.cpp
  figure.cpp
  laws.cpp
  published.cpp
  report.cpp
)
target_include_directories(vem_reproduce PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_reproduce PUBLIC vem_studies vem_analysis vem_liggghts)
