# libFuzzer targets (WAVEMESH_FUZZ=ON, clang only): see scripts/fuzz.sh, which configures a
# separate build folder with clang++ and runs them. The top-level CMakeLists compiles every
# library with -fsanitize=fuzzer-no-link,address,undefined when WAVEMESH_FUZZ is on; here
# each target links libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "WAVEMESH_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT TARGET wavemesh_gltf OR NOT TARGET wavemesh_meshio)
  message(FATAL_ERROR "WAVEMESH_FUZZ needs WAVEMESH_BUILD_TOOLS=ON (the glTF and mesh readers)")
endif()
if(NOT TARGET wavemesh_test_support)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../support ${CMAKE_BINARY_DIR}/tests/support)
endif()

set(WAVEMESH_FUZZ_TARGETS
  fuzz_stream_decode
  fuzz_stream_decoder
  fuzz_gltf_read
  fuzz_gltf_encode
  fuzz_mesh_read
  fuzz_round_trip
)
add_custom_target(wavemesh_fuzz_targets)
foreach(target ${WAVEMESH_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wavemesh wavemesh_gltf wavemesh_meshio wavemesh_test_support)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  add_dependencies(wavemesh_fuzz_targets ${target})
endforeach()

# The seed maker (an ordinary program, built with the same flags; the generated meshes of
# its attribute seeds come from tests/support).
add_executable(wavemesh-make-fuzz-seeds make_fuzz_seeds.cpp)
target_link_libraries(wavemesh-make-fuzz-seeds PRIVATE wavemesh wavemesh_gltf wavemesh_meshio wavemesh_test_support)
add_dependencies(wavemesh_fuzz_targets wavemesh-make-fuzz-seeds)
