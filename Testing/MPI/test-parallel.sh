#!/usr/bin/env bash
# pvbatch under mpirun on 1, 2, 3 and 4 ranks: every scene of TestParallelRender.py composited
# exactly and within 1/255 of the 1-rank image (TestParallelCompare.py, which also writes the
# compositor's cost to <output dir>/parallel-cost.md); then the fallback frames of
# TestParallelFallbacks.py on 1 and 3 ranks (TestParallelFallbacksCompare.py).
# Usage: test-parallel.sh <plugin.so> <source dir> <output dir>
set -euo pipefail
plugin="$1"
src="$2"
out="$3"
source "$(dirname "${BASH_SOURCE[0]}")/mpi-common.sh"
mkdir -p "$out"
# The data files are written by the first run (np1) and read by all: none left from earlier runs.
rm -f "$out/volume.vti" "$out/volume.vtk"
# Each run gets its own X server, and one rank's abort would leave the others waiting in MPI,
# hence the time limit: a run takes 20-40 s on an idle 2-core machine (26 scenes), several times
# that when other jobs load it; a hang is caught here and fails both attempts.
scripts="$src/Testing/MPI"
for n in 1 2 3 4; do
  with_retries 2 "$out/np$n" own_xvfb timeout 600 mpirun -np "$n" --oversubscribe pvbatch \
    "$scripts/TestParallelRender.py" "$plugin" "$out" "np$n"
done
pvpython "$scripts/TestParallelCompare.py" "$out" np1 np2 np3 np4
for n in 1 3; do
  with_retries 2 "$out/fallbacks-np$n" own_xvfb timeout 300 mpirun -np "$n" --oversubscribe \
    pvbatch "$scripts/TestParallelFallbacks.py" "$plugin" "$out" "np$n"
done
pvpython "$scripts/TestParallelFallbacksCompare.py" "$out" np1 np3
