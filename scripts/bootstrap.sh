#!/usr/bin/env bash
# Sets up a fresh Debian 12 machine for Wavemesh, builds it in Release and runs the main
# job on a sample the project generated itself: encode, then print the stream's levels.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(cmake g++ make libgtest-dev libdraco-dev)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${as_root[@]}" apt-get update -q
  "${as_root[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

build=${WAVEMESH_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2

sample=samples/bumpy-sphere.obj
out="$build/bumpy-sphere.wmz"
"$build/transcoder/gltf-transcode" encode "$sample" "$out"
"$build/transcoder/gltf-transcode" info "$out"
