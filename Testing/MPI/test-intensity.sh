#!/usr/bin/env bash
# Maximum and minimum intensity projection as "Octree Volume" under pvbatch on 1, 2 and 4 ranks;
# the images must not depend on the rank count.
# Usage: test-intensity.sh <plugin.so> <source dir> <out dir>
set -euo pipefail
plugin="$1" src="$2" out="$3"
source "$src/Testing/MPI/mpi-common.sh"
rm -rf "$out"
mkdir -p "$out"
for n in 1 2 4; do
  with_retries 2 "$out/np$n" own_xvfb timeout 300 mpirun -np "$n" pvbatch \
    "$src/Testing/MPI/TestIntensityParallel.py" "$plugin" "$out" "np$n"
done
pvpython "$src/Testing/MPI/TestIntensityParallelCompare.py" "$out" 1 2 4
