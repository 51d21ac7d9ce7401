# wavemesh_gltf: EXT_wavemesh_compression on glTF 2.0 assets (see include/wavemesh/gltf.h).
# JSON through nlohmann::json (nlohmann-json3-dev); KHR_draco_mesh_compression through
# libdraco's bare Encoder/Decoder (libdraco-dev). tinygltf is not used: see the header.
find_package(nlohmann_json 3.2 REQUIRED)
find_package(draco REQUIRED CONFIG)

add_library(wavemesh_gltf STATIC
  src/accessor_data.cpp
  src/asset_io.cpp
  src/decode_asset.cpp
  src/describe.cpp
  src/draco_bridge.cpp
  src/encode_asset.cpp
  src/primitive_data.cpp
  src/workspace.cpp
)
target_include_directories(wavemesh_gltf PUBLIC include PRIVATE src)
target_link_libraries(wavemesh_gltf PUBLIC wavemesh nlohmann_json::nlohmann_json PRIVATE draco::draco)

# wavemesh-make-gltf-samples FOLDER: writes the glTF sample assets of samples/gltf/.
add_executable(wavemesh-make-gltf-samples ${CMAKE_SOURCE_DIR}/samples/make_gltf_samples.cpp)
target_link_libraries(wavemesh-make-gltf-samples PRIVATE wavemesh_gltf)
