# Bad input (issue 7, item 3): broken scene and study files with the exact error each must give
# (cases/ + manifest.json), through the library and the `vem` binary; unusable run folders and
# full disks.
add_executable(badinput_tests
  test_bad_input.cpp
  test_campaign.cpp
  test_folders.cpp
  test_kill.cpp
  test_runs_engine.cpp
  test_schedule.cpp
)
target_link_libraries(badinput_tests PRIVATE vem_protocol vem_studies GTest::gtest_main)
target_compile_definitions(badinput_tests PRIVATE VEM_BINARY="$<TARGET_FILE:vem>"
                                                  BADINPUT_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
add_dependencies(badinput_tests vem)
gtest_discover_tests(badinput_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS badinput)
