find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(engine_tests
  engine/test_smoke.cpp
)
target_link_libraries(engine_tests PRIVATE vem_dem GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
