# wavemesh-bench: Wavemesh against Draco (compression levels 7 and 10) on the same meshes,
# plus a scaling test on generated meshes. See README.md in this directory.
find_package(draco REQUIRED CONFIG)

add_executable(wavemesh-bench
  wavemesh_bench.cpp
  sphere_mesh.cpp
  mesh_distance.cpp
)
target_include_directories(wavemesh-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wavemesh-bench PRIVATE wavemesh wavemesh_meshio draco::draco)
