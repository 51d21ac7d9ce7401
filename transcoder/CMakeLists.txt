# Mesh file I/O (OBJ, OFF, PLY, STL) and the gltf-transcode command-line tool.

add_library(wavemesh_meshio STATIC mesh_io.cpp)
target_include_directories(wavemesh_meshio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wavemesh_meshio PUBLIC wavemesh)

find_package(Threads REQUIRED)
# batch.cpp: many files at once on a thread pool; progress.cpp: the progress line.
add_executable(gltf-transcode gltf_transcode.cpp batch.cpp progress.cpp)
target_link_libraries(gltf-transcode PRIVATE wavemesh_meshio wavemesh_gltf Threads::Threads)
