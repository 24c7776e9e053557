# engine/dem: the DEM core (depends on nothing above it).
add_library(vem_dem STATIC
  dem/contact_scales.cpp
  dem/fire.cpp
  dem/inertia.cpp
  dem/neighbor_list.cpp
  dem/observables.cpp
  dem/spatial_order.cpp
  dem/stepper.cpp
  dem/subnormals.cpp
  dem/system.cpp
  dem/vector_width.cpp
)
target_include_directories(vem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_dem PUBLIC OpenMP::OpenMP_CXX)

# engine/vem: the Void Expansion Method protocol and the scene format (the only JSON layer).
add_library(vem_protocol STATIC
  vem/binary_io.cpp
  vem/cycle_record.cpp
  vem/inflection_estimate.cpp
  vem/json_reader.cpp
  vem/machine_info.cpp
  vem/placement.cpp
  vem/protocol.cpp
  vem/relaxation.cpp
  vem/scene.cpp
  vem/scene_json.cpp
  vem/snapshot_io.cpp
)
target_include_directories(vem_protocol PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/vem)
target_link_libraries(vem_protocol PUBLIC vem_dem nlohmann_json::nlohmann_json)

# engine/cli: the engine-level subcommands of `vem` (run); the binary itself is assembled in
# validation/cli, the top of the dependency graph.
set(VEM_BUILD_INFO ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp)
add_custom_target(vem_build_info
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${VEM_BUILD_INFO}
          -DVERSION=${PROJECT_VERSION}
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_RELEASE}$<$<BOOL:${VEM_NATIVE}>: -march=native>"
          -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${VEM_BUILD_INFO}
  COMMENT "Build identity")
add_library(vem_cli_engine STATIC
  cli/command_run.cpp
  ${VEM_BUILD_INFO}
)
add_dependencies(vem_cli_engine vem_build_info)
target_include_directories(vem_cli_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli)
target_link_libraries(vem_cli_engine PUBLIC vem_protocol CLI11::CLI11)
