# GoogleTest suites: one executable, wavemesh_tests, from every tests/*_test.cpp.
find_package(GTest REQUIRED)
find_package(Threads REQUIRED)
include(GoogleTest)

# The samples may have added the support library already.
if(NOT TARGET wavemesh_test_support)
  add_subdirectory(support)
endif()

file(GLOB WAVEMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(NOT TARGET wavemesh_meshio)
  # Without the transcoder (WAVEMESH_BUILD_TOOLS=OFF) there is no mesh reader: leave out
  # the suites that need it.
  message(WARNING "wavemesh_meshio not built: the mesh_io, corpus and samples suites left out")
  list(FILTER WAVEMESH_TEST_SOURCES EXCLUDE REGEX "/(mesh_io|corpus|samples|batch|hostile_input|gltf_[a-z_]+)_test\\.cpp$")
endif()

add_executable(wavemesh_tests ${WAVEMESH_TEST_SOURCES})
# The benchmark's surface distance has no dependency: its suite (mesh_distance_test.cpp)
# builds it from bench/ whether or not the benchmark itself is built.
target_sources(wavemesh_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench/mesh_distance.cpp)
target_include_directories(wavemesh_tests PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(wavemesh_tests PRIVATE
  GTest::gtest_main wavemesh wavemesh_test_support Threads::Threads)
if(TARGET wavemesh_meshio)
  target_link_libraries(wavemesh_tests PRIVATE wavemesh_meshio)
endif()
if(TARGET wavemesh_gltf)
  target_link_libraries(wavemesh_tests PRIVATE wavemesh_gltf)
endif()
# hostile_input_test.cpp runs the command-line tool for its exit status.
if(TARGET gltf-transcode)
  add_dependencies(wavemesh_tests gltf-transcode)
  target_compile_definitions(wavemesh_tests PRIVATE WAVEMESH_TRANSCODE_PATH="$<TARGET_FILE:gltf-transcode>")
endif()
# The shared corpus beside the checkout; WAVEMESH_CORPUS in the environment overrides it.
# The committed sample meshes, checked by samples_test.cpp.
target_compile_definitions(wavemesh_tests PRIVATE
  WAVEMESH_CORPUS_DIR="${CMAKE_SOURCE_DIR}/../shared/corpus"
  WAVEMESH_SAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../samples")
# batch_test.cpp runs the gltf-transcode program itself.
if(TARGET gltf-transcode)
  add_dependencies(wavemesh_tests gltf-transcode)
  target_compile_definitions(wavemesh_tests PRIVATE WAVEMESH_TRANSCODE_PATH="$<TARGET_FILE:gltf-transcode>")
endif()

# Every test runs in its own process; a hang ends at TIMEOUT instead of blocking the run.
gtest_discover_tests(wavemesh_tests
  DISCOVERY_TIMEOUT 120
  PROPERTIES TIMEOUT 900)
