#!/usr/bin/env bash
# The benchmark of time against error (issue 5): vtkOctreeVolumeMapper against VTK's
# fixed-point, GPU (Mesa llvmpipe here) and smart volume mappers, every image compared with an
# independent float64 reference. Installs what is missing, builds if needed, runs under Xvfb.
#   Usage: Testing/Scripts/benchmark.sh [--quick] [--out DIR] [more benchmark.py options]
# Writes DIR/results.md, DIR/results.json and DIR/plots/*.png (default DIR:
# benchmark-results/ in the repository, or benchmark-results-quick/ with --quick).
# --quick (small sizes, about 30 s) is what CI runs; the full run took 42 minutes on 2 cores
# shared with other jobs (less on a quiet machine).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out=""
quick=0
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="$2"; shift 2 ;;
    --quick) quick=1; args+=("$1"); shift ;;
    *) args+=("$1"); shift ;;
  esac
done
if [ -z "$out" ]; then
  if [ "$quick" = 1 ]; then out="$root/benchmark-results-quick"; else out="$root/benchmark-results"; fi
fi
if [ "${OCTREEVOLUME_SKIP_INSTALL:-0}" != 1 ]; then
  bash "$here/install-dependencies.sh"
fi
if [ ! -x "$build/Testing/Benchmarks/ovReferenceRender" ] || [ ! -d "$build/lib/paraview-5.11/plugins/OctreeVolume/python" ]; then
  BUILD_DIR="$build" bash "$here/build.sh"
else
  cmake --build "$build" --parallel "$(nproc)" >/dev/null
fi
pydir="$build/lib/paraview-5.11/plugins/OctreeVolume/python"
run=(pvpython "$root/Testing/Benchmarks/benchmark.py" --python-dir "$pydir"
     --bin-dir "$build/Testing/Benchmarks" --out "$out" "${args[@]}")
if [ -n "${DISPLAY:-}" ] && [ "${OCTREEVOLUME_FORCE_XVFB:-0}" != 1 ]; then
  "${run[@]}"
else
  # A server number of our own: concurrent xvfb-run -a calls can race for the same one.
  xvfb-run -a -n $((100 + RANDOM % 800)) -s "-screen 0 1280x1024x24" "${run[@]}"
fi
echo "benchmark: results in $out/results.md"
