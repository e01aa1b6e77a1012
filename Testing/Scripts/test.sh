#!/usr/bin/env bash
# One command from a fresh clone: install dependencies, build, run the whole test suite.
# Usage: Testing/Scripts/test.sh [ctest options, e.g. -L core]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build}"
start=$SECONDS
step=$SECONDS
# lap <what>: prints how long the step that just ended took, and the total so far.
lap() {
  echo "test.sh: $1 in $((SECONDS - step)) s (total $((SECONDS - start)) s)"
  step=$SECONDS
}
bash "$here/install-dependencies.sh"
lap "dependencies"
bash "$here/build.sh"
lap "build"
# Rendering tests need a display: one Xvfb for the whole run (the MPI tests start their own),
# kept from resetting between clients (see mpi-common.sh). Tests run two at a time (each
# renders into its own window; the MPI tests, which start several ranks, run alone: RUN_SERIAL).
cd "$build"
xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" ctest --output-on-failure --timeout 900 \
  --parallel "${CTEST_PARALLEL_LEVEL:-2}" "$@"
lap "ctest"
# Without a label filter (the full suite, as CI runs it): the kernel again under sanitizers
# (ASan+UBSan, TSan) and a minute of libFuzzer.
if [ "$#" -eq 0 ]; then
  bash "$here/test-sanitizers.sh" "$root/build-sanitizers"
  lap "sanitizers"
  bash "$here/test-fuzz.sh" 60 "$root/build-fuzz"
  lap "fuzzing"
fi
