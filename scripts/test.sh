#!/usr/bin/env bash
# Builds (Release) and runs every test. Tests that need ../shared/corpus skip with a
# message when it is absent, unless WAVEMESH_REQUIRE_CORPUS=1 makes that a failure.
# WAVEMESH_SANITIZE=1 builds with AddressSanitizer + UBSan into build-sanitize instead.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${WAVEMESH_SANITIZE:-0}" = 1 ]; then
  build=${WAVEMESH_BUILD_DIR:-build-sanitize}
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWAVEMESH_SANITIZE=ON >/dev/null
else
  build=${WAVEMESH_BUILD_DIR:-build}
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" -j2
ctest --test-dir "$build" --output-on-failure -j2 "$@"
