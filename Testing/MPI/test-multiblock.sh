#!/usr/bin/env bash
# A .vtm of 6 image blocks as "Octree Volume" under pvbatch on 1, 2 and 4 ranks; the images
# must not depend on the rank count. Usage: test-multiblock.sh <plugin.so> <source dir> <out dir>
set -euo pipefail
plugin="$1" src="$2" out="$3"
source "$src/Testing/MPI/mpi-common.sh"
rm -rf "$out"
mkdir -p "$out"
for n in 1 2 4; do
  with_retries 2 "$out/np$n" own_xvfb mpirun -np "$n" pvbatch \
    "$src/Testing/MPI/TestMultiblockParallel.py" "$plugin" "$out" "np$n"
done
pvpython "$src/Testing/MPI/TestMultiblockParallelCompare.py" "$out" 1 2 4
