#!/usr/bin/env bash
# The kernel's tests built with AddressSanitizer, LeakSanitizer and UndefinedBehaviorSanitizer
# (kernel only: ParaView's libraries are not instrumented). Any report fails the run.
# Usage: test-sanitizers.sh [build dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build-sanitizers}"
cmake -S "$root" -B "$build" -G Ninja -DOCTREEVOLUME_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all" \
  > /dev/null
cmake --build "$build" --parallel "$(nproc)"
cd "$build"
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --output-on-failure -L "core|accuracy"
