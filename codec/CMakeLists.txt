# libwavemesh: no dependency but the C++ standard library (and the platform's threads, which
# std::thread needs).
add_library(wavemesh
  src/range_coder.cpp
  src/quantization.cpp
  src/manifold_cut.cpp
  src/mesh_topology.cpp
  src/simplifier.cpp
  src/geometry_coder.cpp
  src/base_mesh_coder.cpp
  src/base_traversal.cpp
  src/side_data.cpp
  src/stream_header.cpp
  src/crc32c.cpp
  src/attribute_values.cpp
  src/wedges.cpp
  src/encoder.cpp
  src/decoder.cpp
)
target_include_directories(wavemesh PUBLIC include PRIVATE src)
# Dequantized floats identical on every build: no fused multiply-add contraction.
target_compile_options(wavemesh PRIVATE -ffp-contract=off)
if(WAVEMESH_THREADS)
  find_package(Threads REQUIRED)
  target_link_libraries(wavemesh PUBLIC Threads::Threads)
else()
  # Everything on the caller's thread; no std::thread is ever constructed.
  target_compile_definitions(wavemesh PUBLIC WAVEMESH_NO_THREADS)
endif()
