#!/usr/bin/env bash
# The kernel's tests under sanitizers (kernel only: ParaView's libraries are not instrumented).
# Any report fails the run.
#  1. AddressSanitizer + LeakSanitizer + UndefinedBehaviorSanitizer (GCC): labels core,
#     accuracy and stress.
#  2. ThreadSanitizer (clang-14): labels core and stress. GCC's libgomp is not built with TSan,
#     so its barriers and thread pool look like races (or hide them); this build uses LLVM's
#     OpenMP runtime (libomp-14-dev) with its Archer tool (libarcher.so), which tells TSan about
#     every OpenMP synchronisation (parallel regions, barriers, dynamic scheduling) through
#     OMPT. libomp's own code is not instrumented (ignore_noninstrumented_modules=1); Archer's
#     annotations stand in for it. A canary with a deliberate race inside `omp parallel for`
#     must be reported first, so a TSan that sees nothing fails the run instead of passing.
# Usage: test-sanitizers.sh [build dir prefix]   (default: <repo>/build-sanitizers, -tsan)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build-sanitizers}"
jobs="$(nproc)"

# The SIMD path for AVX2, SSE4 and the emulated baseline only (HWY_DISABLED_TARGETS: AVX3_DL,
# AVX3 and SSSE3 = 128 + 256 + 4096): for every target, ovFastPath.cxx alone takes over 6
# minutes under the sanitizers on 2 cores. AVX-512 runs in the ordinary build's tests.
hwy_static="-DHWY_DISABLED_TARGETS=4480"

echo "== ASan + LSan + UBSan (GCC): core, accuracy, stress"
cmake -S "$root" -B "$build" -G Ninja -DOCTREEVOLUME_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all $hwy_static" \
  > /dev/null
cmake --build "$build" --parallel "$jobs" --target ovCoreTests ovAccuracyTests ovStressTests
(cd "$build" &&
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --output-on-failure --parallel "$jobs" -L "core|accuracy|stress")

echo "== TSan (clang-14, LLVM libomp + Archer): core, stress"
tsan="$build-tsan"
archer=/usr/lib/llvm-14/lib/libarcher.so
libomp_dir=/usr/lib/llvm-14/lib
for f in /usr/bin/clang++-14 "$archer" "$libomp_dir/libomp.so"; do
  [ -e "$f" ] || { echo "test-sanitizers: $f missing (install clang-14 libomp-14-dev)"; exit 1; }
done
mkdir -p "$tsan"
tsan_env=(TSAN_OPTIONS="halt_on_error=1:exitcode=66:ignore_noninstrumented_modules=1:second_deadlock_stack=1"
  OMP_TOOL_LIBRARIES="$archer" ARCHER_OPTIONS="verbose=0" LD_LIBRARY_PATH="$libomp_dir")
tsan_flags="-fsanitize=thread -fno-omit-frame-pointer -g $hwy_static"
# The canary: must be caught.
cat > "$tsan/canary.cxx" <<'EOF'
#include <cstdio>
int main()
{
  long sum = 0;
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 100000; ++i)
    sum += i; // the race TSan must report
  std::printf("%ld\n", sum);
  return 0;
}
EOF
clang++-14 $tsan_flags -fopenmp=libomp -L"$libomp_dir" "$tsan/canary.cxx" -o "$tsan/canary"
if env "${tsan_env[@]}" "$tsan/canary" > "$tsan/canary.log" 2>&1; then
  echo "test-sanitizers: TSan did not see the canary's race inside an OpenMP loop"; exit 1
fi
grep -q "WARNING: ThreadSanitizer: data race" "$tsan/canary.log" ||
  { cat "$tsan/canary.log"; echo "test-sanitizers: the canary failed without a TSan report"; exit 1; }
echo "TSan canary: race reported, as it must be"

cmake -S "$root" -B "$tsan" -G Ninja -DOCTREEVOLUME_CORE_ONLY=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS="$tsan_flags" \
  -DOpenMP_CXX_FLAGS="-fopenmp=libomp" -DOpenMP_CXX_LIB_NAMES=omp \
  -DOpenMP_omp_LIBRARY="$libomp_dir/libomp.so" > /dev/null
cmake --build "$tsan" --parallel "$jobs" --target ovCoreTests ovStressTests
(cd "$tsan" && env "${tsan_env[@]}" OMP_NUM_THREADS=4 \
  ctest --output-on-failure --parallel "$jobs" -L "core|stress" -E TestCoreHasNoVTK)
