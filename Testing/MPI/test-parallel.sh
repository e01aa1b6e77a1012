#!/usr/bin/env bash
# pvbatch under mpirun on 1, 2, 3 and 4 ranks; the composited images must equal the 1-rank ones.
# Usage: test-parallel.sh <plugin.so> <source dir> <output dir>
set -euo pipefail
plugin="$1"
src="$2"
out="$3"
source "$(dirname "${BASH_SOURCE[0]}")/mpi-common.sh"
mkdir -p "$out"
# Each run gets its own X server, and one rank's abort would leave the others waiting in MPI,
# hence the time limit; a normal run takes seconds.
for n in 1 2 3 4; do
  with_retries 3 "$out/np$n" own_xvfb timeout 90 mpirun -np "$n" --oversubscribe pvbatch \
    "$src/Testing/MPI/TestParallelRender.py" "$plugin" "$out" "np$n"
done
pvpython "$src/Testing/MPI/TestParallelCompare.py" "$out" np1 np2 np3 np4
