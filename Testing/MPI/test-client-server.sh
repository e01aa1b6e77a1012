#!/usr/bin/env bash
# pvserver (1 rank, then 2 under mpirun) with a pvpython client that loads the plugin on both
# sides and renders remotely; the images (Front To Back, First Hit with a sphere, maximum
# intensity projection with the sphere) must match the
# builtin ones within 1/255, and the 2-rank servers' log must show every frame composited exactly.
# A 2-rank tile display (--tdx=2) must render, end, and leave the volume to IceT.
# Usage: test-client-server.sh <plugin.so> <source dir> <output dir>
set -euo pipefail
# A private X server with room for many clients (server ranks and client share it), not
# resetting when its last client leaves (see mpi-common.sh).
if [ -z "${OCTREEVOLUME_OWN_XVFB:-}" ]; then
  export OCTREEVOLUME_OWN_XVFB=1
  exec xvfb-run -a -s "-screen 0 1280x1024x24 -maxclients 2048 -noreset" bash "$0" "$@"
fi
plugin="$1"
src="$2"
out="$3"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
mkdir -p "$out"
client="$src/Testing/MPI/TestClientServer.py"
timeout 120 pvpython "$client" "$plugin" "$out/builtin.png"

# The compositor's decision per frame appears in the servers' rendering log at INFO.
run_server() { # <ranks> <tag> [ReplicationGroupSize [server options]]
  local n="$1" tag="$2" group="${3:-}" options="${4:-}" log="$out/server-$2.log" pid port=""
  if [ "$n" -eq 1 ]; then
    PARAVIEW_LOG_RENDERING_VERBOSITY=INFO pvserver --server-port=0 > "$log" 2>&1 &
  else
    # shellcheck disable=SC2086
    PARAVIEW_LOG_RENDERING_VERBOSITY=INFO mpirun -np "$n" --oversubscribe pvserver \
      --server-port=0 $options > "$log" 2>&1 &
  fi
  pid=$!
  # Port 0 lets the server pick a free port; it prints it when ready.
  for _ in $(seq 1 300); do
    port="$(sed -n 's/.*Accepting connection(s): [^:]*:\([0-9][0-9]*\).*/\1/p' "$log" | head -1)"
    [ -n "$port" ] && break
    kill -0 "$pid" 2> /dev/null || { cat "$log"; echo "server died"; return 1; }
    sleep 0.2
  done
  [ -n "$port" ] || { cat "$log"; kill "$pid"; echo "server never listened"; return 1; }
  local rc=0
  timeout 180 pvpython "$client" "$plugin" "$out/$tag.png" "$port" $group || rc=$?
  # The server exits when the client disconnects; make sure of it.
  for _ in $(seq 1 50); do kill -0 "$pid" 2> /dev/null || break; sleep 0.2; done
  kill "$pid" 2> /dev/null || true
  wait "$pid" 2> /dev/null || true
  # The server's OpenGL errors reach CTest's output (its FAIL_REGULAR_EXPRESSION fails on them).
  grep -h "OpenGL errors detected\|Mesa: User error" "$log" || true
  return "$rc"
}

# A run that fails is retried once (X connections were seen to drop when X servers start at
# the same moment); a real failure fails twice.
retried() { # <run_server arguments>: once more if it fails
  run_server "$@" || { echo "RETRY: server run '$*' failed; once more"; run_server "$@"; }
}
retried 1 server1
retried 2 server2
# Replication groups on the server: one group of 2 (each pixel from one rank), and automatic.
retried 2 server2k2 2
retried 2 server2k0 0
# A tile display: the server ranks show IceT's tiles, the volume is left to IceT (a fallback).
retried 2 server2tile 1 --tdx=2
for tag in server2 server2k2 server2k0; do
  if grep -q "Octree Volume: left to IceT" "$out/server-$tag.log" ||
    ! grep -q "Octree Volume: exact compositing" "$out/server-$tag.log"; then
    grep "Octree Volume" "$out/server-$tag.log" | sort | uniq -c | head
    echo "FAILED: $tag: not every frame was composited exactly"
    exit 1
  fi
done
tile_log="$out/server-server2tile.log"
if ! grep -q "Octree Volume: left to IceT, not configured: a tile display" "$tile_log"; then
  grep "Octree Volume" "$tile_log" | sort | uniq -c | head
  echo "FAILED: the tile display did not leave the volume to IceT"
  exit 1
fi
pvpython - "$out" "$src/Testing/Python" << 'PY'
import sys
import numpy as np
sys.path.insert(0, sys.argv[2])
from ovtest import read_png as read
out = sys.argv[1]
ref = read(out + "/builtin.png")
visible = float(np.mean(np.abs(ref - np.array([25, 25, 38])).max(axis=2) > 8))
ok = visible > 0.15
print("builtin image: %.1f %% of the pixels show the volume" % (100 * visible))
for suffix in ("", "_FirstHit", "_MaxIntensity"):
    ref = read("%s/builtin%s.png" % (out, suffix))
    for tag in ("server1", "server2", "server2k2", "server2k0"):
        d = np.abs(read("%s/%s%s.png" % (out, tag, suffix)) - ref).max(axis=2)
        share = float(np.mean(d > 1))
        print("%s%s vs builtin: max %d/255, pixels over 1/255: %.3f %%"
              % (tag, suffix, d.max(), 100 * share))
        ok = ok and d.max() <= 1
print("ok" if ok else "FAILED")
sys.exit(0 if ok else 1)
PY
