#!/usr/bin/env bash
# Time against error of this checkout's mapper against an older commit's, at the older commit's
# default settings (issue 13: "at equal-or-lower error than the defaults of the code the issue was
# filed with, every scene at least 1.5x faster"). Builds the older commit in a git worktree (once),
# then runs Testing/Benchmarks/benchmark.py of this checkout for both plugins in turn (old, new,
# old, new: the passes alternate so that a change of the machine's load shows as a spread), our
# front-to-back rows only, references cached, and prints per scene the old defaults' time and
# error (sample distance 1) against the fastest new row at equal-or-lower error.
#   Usage: Testing/Scripts/benchmark-against.sh COMMIT [--passes N] [--out DIR] [benchmark.py options]
# Example (issue 13's figure): bash Testing/Scripts/benchmark-against.sh 13ddc46 --only dense,blobs,shell,mri
# benchmark.py sets the newer settings only where the mapper has them, so the old plugin renders
# with its own defaults. Needs the build of this checkout (Testing/Scripts/build.sh) first.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
build="${BUILD_DIR:-$root/build}"
commit="${1:?usage: benchmark-against.sh COMMIT [--passes N] [--out DIR] [benchmark.py options]}"
shift
passes=2
out="$root/benchmark-against"
args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --passes) passes="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    *) args+=("$1"); shift ;;
  esac
done
sha="$(git -C "$root" rev-parse --short "$commit")"
old="${OLD_TREE:-$root/../octreevolume-$sha}"
if [ ! -d "$old" ]; then
  git -C "$root" worktree add --detach "$old" "$sha"
fi
if [ ! -d "$old/build/lib/paraview-5.11/plugins/OctreeVolume/python" ]; then
  BUILD_DIR="$old/build" bash "$old/Testing/Scripts/build.sh" >"$out.old-build.log" 2>&1 ||
    { echo "benchmark-against: building $sha failed, see $out.old-build.log" >&2; exit 1; }
fi
mkdir -p "$out" "$out/refs"
py() { # plugin python dir, output dir
  local run=(pvpython "$root/Testing/Benchmarks/benchmark.py" --python-dir "$1"
    --bin-dir "$build/Testing/Benchmarks" --out "$2" --skip-large --skip-small --no-convergence
    --labels "octree ftb" --exclude "pre-integrated,no-octree,ET,fixed steps,old defaults,btf,firsthit"
    --ref-cache "$out/refs" "${args[@]}")
  if [ -n "${DISPLAY:-}" ]; then "${run[@]}"; else
    xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" "${run[@]}"; fi
}
for p in $(seq "$passes"); do
  for who in old new; do
    if [ "$who" = old ]; then dir="$old/build"; else dir="$build"; fi
    echo "pass $p $who ($(uptime | sed 's/.*load/load/'))"
    py "$dir/lib/paraview-5.11/plugins/OctreeVolume/python" "$out/$who$p" >"$out/$who$p.log" 2>&1 ||
      { echo "benchmark-against: the $who run failed, see $out/$who$p.log" >&2; exit 1; }
  done
done
python3 - "$out" "$passes" "$sha" <<'EOF'
import json, sys
out, passes, sha = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def rows(who, p):
    return json.load(open("%s/%s%d/results.json" % (out, who, p)))["rows"]
print("| scene | %s defaults (sample distance 1): median ms @ RMSE | this checkout, fastest at "
      "equal-or-lower error: sample distance, median ms @ RMSE | speed-up |" % sha)
print("|---|---|---|---|")
for p in range(1, passes + 1):
    old, new = rows("old", p), rows("new", p)
    for scene in dict.fromkeys(r["scene"] for r in old):
        base = [r for r in old if r["scene"] == scene and r["sd"] == 1.0 and "rmse" in r]
        if not base:
            continue
        b = base[0]
        ok = [r for r in new if r["scene"] == scene and "rmse" in r and r["rmse"] <= b["rmse"]]
        if not ok:
            print("| %s (pass %d) | %.1f @ %.3f | none as accurate | — |" % (scene, p, b["median_ms"], b["rmse"]))
            continue
        f = min(ok, key=lambda r: r["median_ms"])
        print("| %s (pass %d) | %.1f @ %.3f | %g, %.1f @ %.3f | %.2f× |" % (
            scene, p, b["median_ms"], b["rmse"], f["sd"], f["median_ms"], f["rmse"],
            b["median_ms"] / f["median_ms"]))
EOF
