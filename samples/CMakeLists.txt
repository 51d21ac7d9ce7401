# wavemesh-make-samples: writes the sample meshes of this folder (see README.md).
# Needs the generators of tests/support and the mesh writer of transcoder/.
if(NOT TARGET wavemesh_test_support)
  add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../tests/support ${CMAKE_BINARY_DIR}/tests/support)
endif()

if(TARGET wavemesh_meshio)
  add_executable(wavemesh-make-samples make_samples.cpp)
  target_link_libraries(wavemesh-make-samples PRIVATE wavemesh_test_support wavemesh_meshio)
else()
  message(STATUS "wavemesh-make-samples not built: it needs wavemesh_meshio (WAVEMESH_BUILD_TOOLS)")
endif()
