#!/usr/bin/env python3
"""Runs a command under LeakSanitizer and fails on leaks allocated by OctreeVolume's code.

Usage: check-leaks.py --log-dir DIR [--lsan LIB] [--timeout S] -- COMMAND ARGS...

Debian's VTK and ParaView are not built with VTK_DEBUG_LEAKS, so the leak check is LSan's:
liblsan is preloaded into the (uninstrumented) command, which replaces malloc/new with LSan's
allocator and, at exit, reports every block no longer reachable, with the stack that allocated
it. pvpython itself always leaks at exit (Python's interpreter state, Mesa, MPI, ParaView's
singletons), so instead of a suppression file for all of those the reports are attributed: a
leak is ours when the first frame above the allocation that is not allocator plumbing
(malloc/new, libstdc++, libc, a VTK class's static New()) lies in one of our libraries
(libOctreeVolume*.so, the OctreeVolume.so plugin; the generated Python wrapper modules are
excluded, their import-time objects live as long as the interpreter). The command must exit 0,
and LSan must have written a report (an uninstrumented run would pass silently otherwise).

Environment for the command: LD_PRELOAD=liblsan, LSAN_OPTIONS with full (slow) unwinding so
that stacks through code built without frame pointers still reach our frames, and
GALLIUM_DRIVER=softpipe: llvmpipe's JIT registers unwind tables under libgcc's lock, and the
slow unwinder called from inside that allocation deadlocks on it.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--log-dir", required=True)
parser.add_argument("--lsan", default="/usr/lib/x86_64-linux-gnu/liblsan.so.0")
parser.add_argument("--timeout", type=float, default=600)
parser.add_argument("command", nargs=argparse.REMAINDER)
args = parser.parse_args()
command = args.command[1:] if args.command[:1] == ["--"] else args.command
if not command:
    parser.error("no command")
if not os.path.exists(args.lsan):
    print("LeakSanitizer runtime %s not found (Debian package liblsan0)" % args.lsan)
    sys.exit(1)

os.makedirs(args.log_dir, exist_ok=True)
for old in glob.glob(os.path.join(args.log_dir, "lsan.*")):
    os.remove(old)
env = dict(os.environ)
env["LD_PRELOAD"] = args.lsan
env["LSAN_OPTIONS"] = ":".join([
    "detect_leaks=1",
    "exitcode=0",  # judged here, not by LSan
    "log_path=" + os.path.join(args.log_dir, "lsan"),
    "fast_unwind_on_malloc=0",
    "malloc_context_size=40",
    "report_objects=0",
])
env["GALLIUM_DRIVER"] = "softpipe"

print("running under LeakSanitizer:", " ".join(command))
sys.stdout.flush()
try:
    rc = subprocess.call(command, env=env, timeout=args.timeout)
except subprocess.TimeoutExpired:
    print("FAIL: the command ran past %.0f s" % args.timeout)
    sys.exit(1)
if rc != 0:
    print("FAIL: the command exited with %d" % rc)
    sys.exit(1)

OURS = re.compile(r"\((?:[^()]*/)?(?:libOctreeVolume[A-Za-z]*\.so|OctreeVolume\.so)[^()]*\)")
WRAPPER = re.compile(r"/python/octreevolume/[^/()]*\.so\+")
PLUMBING_MODULES = re.compile(
    r"\((?:[^()]*/)?(?:liblsan|libstdc\+\+|libc\.so|libgcc_s|ld-linux)[^()]*\)")
PLUMBING_FUNCTIONS = re.compile(
    r" in (?:__interceptor_\w+|operator new|malloc|calloc|realloc|strdup|__libc_\w+|"
    r"[\w:<>, ]*::New\(\)|vtkObjectFactory::\w+)")
FRAME = re.compile(r"^\s*#(\d+) 0x[0-9a-f]+(.*)$")


def first_real_frame(frames):
    for f in frames[1:]:  # frame 0 is LSan's interceptor
        if PLUMBING_MODULES.search(f) or PLUMBING_FUNCTIONS.search(f):
            continue
        return f
    return ""


logs = sorted(glob.glob(os.path.join(args.log_dir, "lsan.*")))
if not logs:
    print("FAIL: LeakSanitizer wrote no report to %s (not loaded?)" % args.log_dir)
    sys.exit(1)
ours, others, other_bytes = [], 0, 0
for log in logs:
    text = open(log, errors="replace").read()
    for block in re.split(r"\n(?=(?:Direct|Indirect) leak of )", text):
        head = re.match(r"(Direct|Indirect) leak of (\d+) byte", block)
        if not head:
            continue
        frames = [line for line in block.splitlines() if FRAME.match(line)]
        frame = first_real_frame(frames)
        if OURS.search(frame) and not WRAPPER.search(frame):
            ours.append(block.strip())
        else:
            others += 1
            other_bytes += int(head.group(2))
print("LeakSanitizer: %d leak report(s) from Python, Mesa, MPI and ParaView ignored (%d bytes); "
      "%d attributed to OctreeVolume" % (others, other_bytes, len(ours)))
for block in ours:
    print(block)
    print()
if ours:
    print("FAIL: %d leak(s) allocated by OctreeVolume code (reports in %s)" % (len(ours), args.log_dir))
    sys.exit(1)
print("ok")
