cmake_minimum_required(VERSION 3.25)
project(vem VERSION 0.1.0 LANGUAGES CXX)

# Release by default; no -ffast-math anywhere: the default build gives the same results run after run.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# A separately named native build for benchmarks only: cmake -DVEM_NATIVE=ON.
option(VEM_NATIVE "Compile with -march=native (benchmarks only; results may differ in the last bits)" OFF)
option(VEM_BUILD_TESTS "Build the test suite" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# No code reads errno after a math call; without this flag every sqrt carries a branch to the
# library's error path. Results are unchanged (IEEE sqrt either way).
add_compile_options(-fno-math-errno)
# No product fused into a sum (GCC fuses by default, also under -std=c++20, wherever FMA is
# there): the kernels compiled for AVX-512 at run time (engine/dem/vector_width.hpp) must give the
# generic build's bits. Without FMA (the generic x86-64 build) this changes nothing.
add_compile_options(-ffp-contract=off)
# GCC notes the passing of 256-bit vectors at the end of every file that instantiates a damping
# policy for them (engine/dem/double4.hpp); they are always inlined and never cross a call.
add_compile_options(-Wno-psabi)
if(VEM_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(GSL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(engine)
add_subdirectory(validation)

if(VEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
