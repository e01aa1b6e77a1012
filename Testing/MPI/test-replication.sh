#!/usr/bin/env bash
# Replication groups under pvbatch --symmetric: G x K in 4x1, 2x2, 1x4, 3x1, 1x3 and automatic on
# 4 ranks (content in one octant; automatic also with even content); images against the 1-rank
# ones, work counters per rank into a Markdown table (<output dir>/load-balance.md).
# Usage: test-replication.sh <plugin.so> <source dir> <output dir>
set -euo pipefail
plugin="$1"
src="$2"
out="$3"
source "$(dirname "${BASH_SOURCE[0]}")/mpi-common.sh"
mkdir -p "$out"
# <ranks> <ReplicationGroupSize> <tag> <scene>
for config in "1 1 np1k1 skew" "4 1 np4k1 skew" "4 2 np4k2 skew" "4 4 np4k4 skew" \
  "4 0 np4k0 skew" "3 1 np3k1 skew" "3 3 np3k3 skew" "1 1 np1even even" "4 0 np4k0even even"; do
  set -- $config
  with_retries 4 "$out/$3" own_xvfb timeout 150 mpirun -np "$1" --oversubscribe pvbatch \
    --symmetric "$src/Testing/MPI/TestReplicationGroupsRender.py" "$plugin" "$out" "$3" "$2" "$4"
done
pvpython "$src/Testing/MPI/TestReplicationGroupsCompare.py" "$out"
