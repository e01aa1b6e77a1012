#!/usr/bin/env bash
# Configures and builds OctreeVolume (plugin, kernel, tests, benchmarks) into ${BUILD_DIR:-build}.
# Extra arguments go to the CMake configure step.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" "$@"
cmake --build "$build" --parallel "$(nproc)"
