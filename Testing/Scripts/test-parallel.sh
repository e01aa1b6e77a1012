#!/usr/bin/env bash
# pvbatch under mpirun on 1, 2, 3 and 4 ranks; the composited images must equal the 1-rank ones.
# Usage: test-parallel.sh <plugin.so> <source dir> <output dir>
set -euo pipefail
plugin="$1"
src="$2"
out="$3"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
# One thread per rank: the ranks already outnumber the cores.
export OMP_NUM_THREADS=1
mkdir -p "$out"
for n in 1 2 3 4; do
  timeout 240 mpirun -np "$n" --oversubscribe pvbatch "$src/Testing/Python/TestParallelRender.py" \
    "$plugin" "$out" "np$n"
done
pvpython "$src/Testing/Python/TestParallelCompare.py" "$out" np1 np2 np3 np4
