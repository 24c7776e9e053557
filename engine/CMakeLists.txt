# engine/dem: the DEM core (depends on nothing above it).
add_library(vem_dem STATIC
  dem/inertia.cpp
  dem/neighbor_list.cpp
  dem/observables.cpp
  dem/stepper.cpp
  dem/system.cpp
)
target_include_directories(vem_dem PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vem_dem PUBLIC OpenMP::OpenMP_CXX)
