# Test meshes and independent checks, shared by the test suites, the samples and the benchmark.
add_library(wavemesh_test_support STATIC
  mesh_generators.cpp
  lossless_check.cpp
  mesh_stats.cpp
)
target_include_directories(wavemesh_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wavemesh_test_support PUBLIC wavemesh)
