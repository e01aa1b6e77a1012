# Sourced by the MPI test scripts (test-parallel.sh, test-replication.sh).
# MPI as root (CI runs as root), more ranks than cores, one OpenMP thread per rank.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
export OMP_NUM_THREADS=1
OCTREEVOLUME_XVFB_ARGS="-screen 0 1280x1024x24 -maxclients 2048 -noreset"

# own_xvfb <command...>: runs the command with an X server of its own, from a random display
# number up (runs started at the same moment by other jobs then do not pick the same one), with
# room for many clients, and -noreset: by default an X server resets itself whenever its last
# client disconnects and drops the connections that arrive meanwhile, so a rank whose
# XOpenDisplay came just after another rank's probe connection closed got "bad X server
# connection" and aborted (measured: 45 % of rapid connections failed without -noreset, none
# with it). xvfb-run's own default arguments are replaced by -s, -noreset with them.
own_xvfb() {
  xvfb-run -a -n "$((100 + RANDOM % 800))" -s "$OCTREEVOLUME_XVFB_ARGS" "$@"
}

# with_retries <attempts> <log prefix> <command...>: runs the command until it succeeds, at most
# <attempts> times, each attempt's output in <log prefix>.attempt<N>.log (and shown), and says
# RETRY when it runs it again: a safety net for start-up failures outside our code (before
# -noreset, "bad X server connection" or "remote rendering ... is not available" and a hang);
# a real failure fails every time.
with_retries() {
  local attempts="$1" prefix="$2" attempt rc
  shift 2
  for attempt in $(seq 1 "$attempts"); do
    rc=0
    "$@" > "$prefix.attempt$attempt.log" 2>&1 || rc=$?
    grep -v '^\s*$' "$prefix.attempt$attempt.log" | grep -v '^ \|^\x1b\[0m$' | tail -4 || true
    # OpenGL errors logged by any rank reach CTest's output (its FAIL_REGULAR_EXPRESSION fails
    # the test on them), not only the log file.
    grep -h "OpenGL errors detected\|Mesa: User error" "$prefix.attempt$attempt.log" || true
    [ "$rc" -eq 0 ] && return 0
    grep -m3 "ERR|\|Error\|Traceback" "$prefix.attempt$attempt.log" || true
    echo "RETRY: '$*' ended with status $rc (attempt $attempt of $attempts)"
  done
  return "$rc"
}
