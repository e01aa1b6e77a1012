#!/usr/bin/env bash
# Installs the build into a scratch prefix and checks that the installed plugin loads and the
# installed Python module imports.   Usage: test-install.sh <build dir> <source dir>
set -euo pipefail
build="$1"
src="$2"
prefix="$(mktemp -d)"
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > /dev/null
plugin="$(find "$prefix" -name OctreeVolume.so | head -1)"
pydir="$(dirname "$plugin")/python"
test -f "$plugin" || { echo "no OctreeVolume.so installed"; exit 1; }
pvpython "$src/Testing/Representation/TestLoadPlugin.py" "$plugin"
PYTHONPATH="$pydir" pvpython -c "
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper
m = vtkOctreeVolumeMapper()
m.SetSampleDistance(1e9)
assert m.GetSampleDistance() == 100.0, m.GetSampleDistance()
print('installed module imports:', m.GetClassName())
"
