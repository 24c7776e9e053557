# Stability suite (issue 7, item 2): extreme scenes through the `vem` binary, the blow-up
# detector, and the set-up of a 10^6-particle scene.
add_executable(stability_tests
  test_extreme_scenes.cpp
  test_blowup.cpp
  test_million.cpp
)
target_link_libraries(stability_tests PRIVATE vem_protocol GTest::gtest_main)
target_include_directories(stability_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(stability_tests PRIVATE VEM_BINARY="$<TARGET_FILE:vem>")
add_dependencies(stability_tests vem)
gtest_discover_tests(stability_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS stability)

# The cost of the blow-up check against a whole step (docs/stability.md): a program, not a test.
add_executable(stability_blowup_cost blowup_cost.cpp)
target_link_libraries(stability_blowup_cost PRIVATE vem_protocol)
