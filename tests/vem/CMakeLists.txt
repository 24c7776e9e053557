# Tests of engine/vem: scene files, placement, the protocol end to end, checkpoints.
add_executable(vem_tests
  test_end_to_end.cpp
  test_energy_stop.cpp
  test_growth_check.cpp
  test_placement.cpp
  test_resume.cpp
  test_scene_parsing.cpp
)
target_link_libraries(vem_tests PRIVATE vem_protocol GTest::gtest_main)
target_compile_definitions(vem_tests PRIVATE VEM_BINARY="$<TARGET_FILE:vem>")
add_dependencies(vem_tests vem)
gtest_discover_tests(vem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
