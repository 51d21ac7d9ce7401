#!/usr/bin/env bash
# Runs the Khronos glTF-Validator on what gltf-transcode writes: every glTF sample of
# samples/gltf and every asset of the shared corpus (../shared/corpus/gltf, or
# $WAVEMESH_CORPUS/gltf), encoded with EXT_wavemesh_compression without and with fallback
# (.glb and .gltf), with --codec draco, and decoded back (full and level 0). Fails on any
# validator error that the input asset does not have itself (see tools/validator/validate.mjs).
# Needs node and npm; installs the pinned validator with `npm ci` into tools/validator.
# A missing corpus is skipped with a message unless WAVEMESH_REQUIRE_CORPUS=1.
#
#   scripts/validate-gltf.sh            (builds with WAVEMESH_BUILD_DIR, default build/)
set -euo pipefail
cd "$(dirname "$0")/.."

build=${WAVEMESH_BUILD_DIR:-build}
if [ ! -x "$build/transcoder/gltf-transcode" ]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" -j2 --target gltf-transcode
fi
tool=$(cd "$build/transcoder" && pwd)/gltf-transcode

(cd tools/validator && npm ci --no-audit --no-fund --loglevel=error >/dev/null)

inputs=(samples/gltf/*.gltf samples/gltf/*.glb)
corpus=${WAVEMESH_CORPUS:-../shared/corpus}/gltf
if [ -d "$corpus" ]; then
  inputs+=("$corpus"/*/*.gltf "$corpus"/*/*.glb)
elif [ "${WAVEMESH_REQUIRE_CORPUS:-0}" = 1 ]; then
  echo "validate-gltf: the glTF corpus is missing at $corpus and WAVEMESH_REQUIRE_CORPUS=1" >&2
  exit 1
else
  echo "validate-gltf: no glTF corpus at $corpus; validating the samples only"
fi

out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
args=()
n=0
for input in "${inputs[@]}"; do
  n=$((n + 1))
  name="$n-$(basename "${input%.*}")"
  files=()
  run() {  # run OUTPUT ARGS...: one gltf-transcode call, its output validated
    local output=$1
    shift
    if ! "$tool" "$@" >"$out/log" 2>&1; then
      echo "validate-gltf: gltf-transcode $* failed:" >&2
      cat "$out/log" >&2
      exit 1
    fi
    files+=("$output")
  }
  run "$out/$name.glb" encode "$input" "$out/$name.glb"
  run "$out/$name.gltf" encode "$input" "$out/$name.gltf"
  run "$out/$name-fallback.glb" encode "$input" "$out/$name-fallback.glb" --fallback
  run "$out/$name-fallback.gltf" encode "$input" "$out/$name-fallback.gltf" --fallback
  run "$out/$name-draco.glb" encode "$input" "$out/$name-draco.glb" --codec draco
  run "$out/$name-decoded.glb" decode "$out/$name.glb" "$out/$name-decoded.glb"
  run "$out/$name-level0.gltf" decode "$out/$name-fallback.gltf" "$out/$name-level0.gltf" --level 0
  args+=(--baseline "$input" "${files[@]}")
done
node tools/validator/validate.mjs --allow-missing-images --quiet "${args[@]}"
