# wavemesh-bench: Wavemesh against Draco (compression levels 7 and 10) on the same meshes,
# plus rate-distortion and a scaling test on generated meshes. See README.md in this directory.
find_package(draco REQUIRED CONFIG)
# ordered_json (the --json document keeps its keys in the order written) needs 3.9.
find_package(nlohmann_json 3.9 REQUIRED)

add_executable(wavemesh-bench
  main.cpp
  bench_options.cpp
  input_mesh.cpp
  measure.cpp
  draco_codec.cpp
  grid_lossless_check.cpp
  summary.cpp
  rate_distortion.cpp
  mesh_distance.cpp
  scaling.cpp
  sphere_mesh.cpp
  report_markdown.cpp
  report_json.cpp
  report_svg.cpp
  stats.cpp
  text_format.cpp
)
target_include_directories(wavemesh-bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wavemesh-bench PRIVATE wavemesh wavemesh_meshio draco::draco nlohmann_json::nlohmann_json)
