find_package(GTest REQUIRED)
include(GoogleTest)

add_subdirectory(engine)
add_subdirectory(vem)
add_subdirectory(analysis)
add_subdirectory(liggghts)
add_subdirectory(reproduce)
