# Tests of engine/dem: physics against analytic results and independent oracles.
add_executable(engine_tests
  test_smoke.cpp
  test_two_body.cpp
  test_species.cpp
  test_periodic.cpp
  test_guards.cpp
  test_neighbor_list.cpp
  test_conservation.cpp
  test_shear.cpp
  test_observables.cpp
  test_determinism.cpp
  test_fire.cpp
  test_spatial_order.cpp
  test_subnormals.cpp
  test_parallel.cpp
  test_integrator.cpp
  test_force_kernel.cpp
  test_contact_scales.cpp
  test_shares_step.cpp
)
target_link_libraries(engine_tests PRIVATE vem_dem GTest::gtest_main)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60)
