#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Wavemesh, builds it in Release and runs the main
# job on samples the project generated itself: encode a mesh and a glTF asset, print their
# levels, and compare the glTF asset's size and decode time with Draco's.
set -euo pipefail
cd "$(dirname "$0")/.."

. scripts/apt-install.sh
# emscripten builds the WebAssembly decoder of web/; chromium runs web/'s browser tests.
packages=(cmake g++ make libgtest-dev libdraco-dev nlohmann-json3-dev emscripten chromium)
# Node.js and npm (for the glTF validator) may come from elsewhere than Debian: only ask
# apt for them when there are none.
command -v node >/dev/null 2>&1 && command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
apt_install "${packages[@]}"

build=${WAVEMESH_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2

tool="$build/transcoder/gltf-transcode"
# A raw mesh into a Wavemesh stream, and a glTF asset into EXT_wavemesh_compression.
"$tool" encode samples/bumpy-sphere.obj "$build/bumpy-sphere.wmz"
"$tool" info "$build/bumpy-sphere.wmz"
"$tool" encode samples/gltf/uv-sphere.gltf "$build/uv-sphere.glb"
"$tool" info "$build/uv-sphere.glb"
"$tool" compare samples/gltf/uv-sphere.gltf

# web/: the WebAssembly decoder and the three.js plugin (npm packages pinned by its lockfile).
(cd web && npm ci --no-audit --no-fund && npm run build)
