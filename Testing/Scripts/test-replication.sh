#!/usr/bin/env bash
# Replication groups under pvbatch --symmetric: G x K in 4x1, 2x2, 1x4, 3x1, 1x3 and automatic on
# 4 ranks (content in one octant; automatic also with even content); images against the 1-rank
# ones, work counters per rank into a Markdown table.
# Usage: test-replication.sh <plugin.so> <source dir> <output dir>
set -euo pipefail
plugin="$1"
src="$2"
out="$3"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
mkdir -p "$out"
# <ranks> <ReplicationGroupSize>; retried like test-parallel.sh (an intermittent X/OpenGL failure
# at start-up aborts or hangs a run; a real failure fails four times).
render() { # <ranks> <ReplicationGroupSize> <tag> <scene>
  xvfb-run -a -n "$((100 + RANDOM % 800))" -s "-screen 0 1280x1024x24 -maxclients 2048" \
    timeout 150 mpirun -np "$1" --oversubscribe pvbatch --symmetric \
    "$src/Testing/Python/TestReplicationGroupsRender.py" "$plugin" "$out" "$3" "$2" "$4"
}
for config in "1 1 np1k1 skew" "4 1 np4k1 skew" "4 2 np4k2 skew" "4 4 np4k4 skew" \
  "4 0 np4k0 skew" "3 1 np3k1 skew" "3 3 np3k3 skew" "1 1 np1even even" "4 0 np4k0even even"; do
  set -- $config
  for attempt in 1 2 3 4; do
    rc=0
    log="$out/$3.attempt$attempt.log"
    render "$1" "$2" "$3" "$4" > "$log" 2>&1 || rc=$?
    [ "$rc" -eq 0 ] && break
    grep -m3 "ERR|\|Error\|Traceback" "$log" || tail -5 "$log"
    [ "$attempt" -eq 4 ] && exit "$rc"
    echo "RETRY: $1 ranks, ReplicationGroupSize $2 ended with status $rc (attempt $attempt)"
  done
done
pvpython "$src/Testing/Python/TestReplicationGroupsCompare.py" "$out"
