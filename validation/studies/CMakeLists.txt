# validation/studies: study files (one per figure), their cases, and the cached parallel runner.
add_library(vem_studies STATIC
  campaign.cpp
  case_runner.cpp
  study.cpp
)
target_include_directories(vem_studies PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_studies PUBLIC vem_protocol)
