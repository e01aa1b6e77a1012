#!/usr/bin/env bash
# libFuzzer over the whole kernel (Testing/Fuzz/ovFuzzRender.cxx): clang-14 with
# -fsanitize=fuzzer,address,undefined, seeded with the checked-in corpus (Testing/Fuzz/corpus/)
# and the inputs that once failed (Testing/Fuzz/regressions/), for a bounded time.
# The kernel is built without OpenMP here (its serial ParallelFor): the target renders on one
# thread anyway, and libFuzzer wants a deterministic, single-threaded callee.
# A failure leaves the input in <build>/artifacts/crash-*: fix the kernel, then add the file to
# Testing/Fuzz/regressions/ (the stress suite replays that folder and the corpus on every run).
# Usage: test-fuzz.sh [seconds (default 60)] [build dir (default <repo>/build-fuzz)]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
seconds="${1:-60}"
build="${2:-$root/build-fuzz}"
command -v clang++-14 > /dev/null || { echo "test-fuzz: clang++-14 missing (install clang-14)"; exit 1; }
mkdir -p "$build/objects" "$build/artifacts" "$build/corpus"
# HWY_DISABLED_TARGETS: the SIMD path for AVX2, SSE4 and the emulated baseline only (AVX3_DL,
# AVX3, SSSE3 = 128 + 256 + 4096 left out; for every target, ovFastPath.cxx alone takes over 6
# minutes under the sanitizers on 2 cores).
flags=(-std=c++17 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined
  -fno-sanitize-recover=undefined -Wno-unknown-pragmas -DHWY_DISABLED_TARGETS=4480
  -I"$root/Rendering/Core")
# One object per source, in parallel; the target links them with libFuzzer's main.
objects=()
for src in "$root"/Rendering/Core/*.cxx "$root/Testing/Fuzz/ovFuzzRender.cxx"; do
  obj="$build/objects/$(basename "${src%.cxx}").o"
  objects+=("$obj")
  clang++-14 "${flags[@]}" -c "$src" -o "$obj" &
  while [ "$(jobs -rp | wc -l)" -ge "$(nproc)" ]; do wait -n; done
done
wait
clang++-14 "${flags[@]}" "${objects[@]}" -lhwy -o "$build/ovFuzzRender"
echo "test-fuzz: replaying the regressions and the corpus"
"$build/ovFuzzRender" -runs=0 "$root/Testing/Fuzz/regressions" "$root/Testing/Fuzz/corpus" \
  > "$build/replay.log" 2>&1 || { tail -40 "$build/replay.log"; exit 1; }
echo "test-fuzz: fuzzing for $seconds s"
# New inputs go to $build/corpus (the checked-in folders are only read).
status=0
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  "$build/ovFuzzRender" -max_total_time="$seconds" -max_len=2048 -timeout=10 -rss_limit_mb=2048 \
  -print_final_stats=1 -artifact_prefix="$build/artifacts/" \
  "$build/corpus" "$root/Testing/Fuzz/regressions" "$root/Testing/Fuzz/corpus" \
  > "$build/fuzz.log" 2>&1 || status=$?
grep -E "^#[0-9]+ +DONE|stat::number_of_executed_units|stat::average_exec_per_sec" "$build/fuzz.log" || true
if [ "$status" -ne 0 ]; then
  tail -60 "$build/fuzz.log"
  echo "test-fuzz: failure; the input is in $build/artifacts/"
  exit "$status"
fi
echo "test-fuzz: clean"
