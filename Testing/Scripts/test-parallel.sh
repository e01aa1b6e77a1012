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
# Each run gets its own X server (from a random display number up, so that runs started at the
# same moment by other jobs do not pick the same one) with room for many clients: ranks sharing one Xvfb were seen
# to lose their X connection ("bad X server connection", also when two xvfb-run -a start at the
# same moment), and one rank's abort then leaves the others waiting in MPI. A run that fails or
# times out is retried up to twice, and says so; a real failure fails three times.
render() { # <ranks>
  xvfb-run -a -n "$((100 + RANDOM % 800))" -s "-screen 0 1280x1024x24 -maxclients 2048" \
    timeout 90 mpirun -np "$1" --oversubscribe pvbatch "$src/Testing/Python/TestParallelRender.py" \
    "$plugin" "$out" "np$1"
}
for n in 1 2 3 4; do
  # Seen about once in ten runs: every rank reports "remote rendering ... is not available"
  # (no usable OpenGL on the fresh X server) and the job hangs; a normal run takes seconds.
  for attempt in 1 2 3; do
    rc=0
    render "$n" || rc=$?
    [ "$rc" -eq 0 ] && break
    [ "$attempt" -eq 3 ] && exit "$rc"
    echo "RETRY: pvbatch on $n ranks ended with status $rc (attempt $attempt); running it again"
  done
done
pvpython "$src/Testing/Python/TestParallelCompare.py" "$out" np1 np2 np3 np4
