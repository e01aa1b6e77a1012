#!/usr/bin/env bash
# One command from a fresh clone: install dependencies, build the plugin, load it into pvbatch
# and render a real volume (the T1 MRI of Debian's insighttoolkit5-examples) as "Octree Volume"
# and as ParaView's own "Volume", printing both representations' first-frame and still-frame
# times and writing both images (Testing/Scripts/demo.py says what is measured).
#   Usage: Testing/Scripts/demo.sh [--file PATH] [--array NAME] [--out DIR] [--size W H]
#          [--frames N]
# --file: any file ParaView reads, or NIfTI; --array: the array to render. Default --out:
# demo-output/ in the repository.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build}"
start=$SECONDS
bash "$here/install-dependencies.sh"
echo "demo.sh: dependencies in $((SECONDS - start)) s"
bash "$here/build.sh"
echo "demo.sh: build done after $((SECONDS - start)) s"
args=("$@")
case " $* " in *" --out "*) ;; *) args+=(--out "$root/demo-output") ;; esac
run=(pvbatch "$here/demo.py" --plugin "$build/lib/paraview-5.11/plugins/OctreeVolume/OctreeVolume.so"
  "${args[@]}")
if [ -n "${DISPLAY:-}" ]; then
  "${run[@]}"
else
  xvfb-run -a -n $((100 + RANDOM % 800)) -s "-screen 0 1280x1024x24 -noreset" "${run[@]}"
fi
echo "demo.sh: done after $((SECONDS - start)) s"
