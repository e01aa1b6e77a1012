# Sourced by the MPI test scripts (test-parallel.sh, test-replication.sh).
# MPI as root (CI runs as root), more ranks than cores, one OpenMP thread per rank.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1

# own_xvfb <command...>: runs the command with an X server of its own, from a random display
# number up (runs started at the same moment by other jobs then do not pick the same one), with
# room for many clients. Ranks sharing one Xvfb were seen to lose their X connection.
own_xvfb() {
  xvfb-run -a -n "$((100 + RANDOM % 800))" -s "-screen 0 1280x1024x24 -maxclients 2048" "$@"
}

# with_retries <attempts> <log prefix> <command...>: runs the command until it succeeds, at most
# <attempts> times, each attempt's output in <log prefix>.attempt<N>.log (and shown), and says
# RETRY when it runs it again. An MPI job of pvbatch fails now and then at start-up here ("bad
# X server connection", or "remote rendering ... is not available" and a hang); a real failure
# fails every time.
with_retries() {
  local attempts="$1" prefix="$2" attempt rc
  shift 2
  for attempt in $(seq 1 "$attempts"); do
    rc=0
    "$@" > "$prefix.attempt$attempt.log" 2>&1 || rc=$?
    grep -v '^\s*$' "$prefix.attempt$attempt.log" | grep -v '^ \|^\x1b\[0m$' | tail -4 || true
    [ "$rc" -eq 0 ] && return 0
    grep -m3 "ERR|\|Error\|Traceback" "$prefix.attempt$attempt.log" || true
    echo "RETRY: '$*' ended with status $rc (attempt $attempt of $attempts)"
  done
  return "$rc"
}
