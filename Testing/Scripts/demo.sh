#!/usr/bin/env bash
# One command from a fresh clone: install dependencies, build, render the default scene to a PNG
# and print its render time.   Usage: Testing/Scripts/demo.sh [ovRenderScene options]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build}"
bash "$here/install-dependencies.sh"
bash "$here/build.sh"
"$build/Testing/Benchmarks/ovRenderScene" --out "$root/octreevolume.png" "$@"
