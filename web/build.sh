#!/usr/bin/env bash
# Builds the WebAssembly modules from the codec's C++ sources with Debian's emscripten:
#   dist/wavemesh_decoder.mjs   the ES-module loader emscripten generates (MODULARIZE)
#   dist/wavemesh_decoder.wasm  the decoder (src/wasm_api.cpp)
#   dist/wavemesh_encoder.{mjs,wasm}  the encoder and the decoder (src/wasm_encoder_api.cpp
#                               and src/wasm_api.cpp), for the glTF-Transform extension; a
#                               module of its own so that the decoder stays small
# The JS API (src/decoder.js) hands the .wasm bytes to the loader itself (read from disk in
# Node, fetched in a browser), so the loader never fetches a file path.
set -euo pipefail
cd "$(dirname "$0")"
root=..

# Debian's emscripten runs its tools on `node`; they find their modules (acorn, ...) only
# through NODE_PATH when the node on PATH is not Debian's.
export NODE_PATH=${NODE_PATH:+$NODE_PATH:}/usr/share/nodejs
command -v em++ >/dev/null || { echo "build.sh: em++ not found (apt-get install emscripten)" >&2; exit 1; }

defines=()
objdir=build/obj

mkdir -p "$objdir" dist
flags=(-O3 -flto -std=c++17 -fno-exceptions -fno-rtti -DNDEBUG -I "$root/codec/include" -I "$root/codec/src")
objects=()
# The decoder and what it links: everything in codec/src but the encoder side (simplifier,
# encoder, manifold cut, quantization of input meshes) is pulled in by the linker only if
# referenced; compiling all of them keeps the list in step with codec/src.
for src in "$root"/codec/src/*.cpp src/wasm_api.cpp src/wasm_encoder_api.cpp; do
  obj=$objdir/$(basename "${src%.cpp}").o
  [ "$src" = src/wasm_encoder_api.cpp ] || objects+=("$obj")
  if [ ! -f "$obj" ] || [ "$src" -nt "$obj" ] || [ "$0" -nt "$obj" ] || [ -n "$(find "$root/codec/include" "$root/codec/src" -name '*.h' -newer "$obj" -print -quit)" ]; then
    echo "em++ $src"
    em++ "${flags[@]}" "${defines[@]}" -c "$src" -o "$obj"
  fi
done

# link NAME OBJECT...: dist/NAME.{mjs,wasm}
link() {
  local name=$1
  shift
  em++ -O3 -flto -fno-exceptions "$@" -o "dist/$name.mjs" \
    -sMODULARIZE=1 -sEXPORT_ES6=1 -sEXPORT_NAME=createWavemeshModule \
    -sENVIRONMENT=web,worker -sALLOW_MEMORY_GROWTH=1 -sMAXIMUM_MEMORY=2gb \
    -sFILESYSTEM=0 -sDISABLE_EXCEPTION_CATCHING=1 -sABORTING_MALLOC=1 \
    -sINCOMING_MODULE_JS_API=wasmBinary,instantiateWasm,onAbort,print,printErr \
    -sEXPORTED_RUNTIME_METHODS=[] -sTOTAL_STACK=1048576
  gzip -9 -c "dist/$name.wasm" | wc -c | awk -v n="$name" '{printf "dist/%s.wasm: %d bytes gzipped\n", n, $1}'
  ls -l "dist/$name.wasm" "dist/$name.mjs" | awk '{print $9": "$5" bytes"}'
}
link wavemesh_decoder "${objects[@]}"
link wavemesh_encoder "${objects[@]}" "$objdir/wasm_encoder_api.o"
