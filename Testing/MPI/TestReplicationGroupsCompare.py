"""Checks the replication-group runs of test-replication.sh and writes the load-balance table.

Usage: pvpython TestReplicationGroupsCompare.py <out dir>
Images: First Hit within 1/255 of the 1-rank image for every layout; translucent (Front To
Back) within 1/255 where one group holds the whole volume (1 x K: each pixel comes from one
rank, so IceT's 8-bit blend adds nothing), and within the data-parallel bound of
TestParallelCompare.py (3/255, at most 2 % of the pixels over 1/255) where several groups'
8-bit images are blended. Work: samples per rank from the mapper's counters (deterministic, unlike
seconds); on the skewed scene pure data parallelism must show the imbalance (max/mean >= 2) and
the automatic layout must stay within 1.2. Writes <out>/load-balance.md.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
from ovtest import read_png, visible  # noqa: E402

out = sys.argv[1]
# (tag, 1-rank reference, label)
configs = [("np4k1", "np1k1", "skewed, 4 ranks, ReplicationGroupSize 1 (data parallel)"),
           ("np4k2", "np1k1", "skewed, 4 ranks, ReplicationGroupSize 2"),
           ("np4k4", "np1k1", "skewed, 4 ranks, ReplicationGroupSize 4"),
           ("np4k0", "np1k1", "skewed, 4 ranks, automatic (0)"),
           ("np3k1", "np1k1", "skewed, 3 ranks, ReplicationGroupSize 1 (data parallel)"),
           ("np3k3", "np1k1", "skewed, 3 ranks, ReplicationGroupSize 3"),
           ("np4k0even", "np1even", "even, 4 ranks, automatic (0)")]
failed = False
views = [(m, c) for m in ("FrontToBack", "FirstHit") for c in ("perspective", "parallel")]
for ref_tag in ("np1k1", "np1even"):
    for mode, camera in views:
        ref = read_png(os.path.join(out, "%s_%s_%s.png" % (ref_tag, mode, camera)))
        if visible(ref) < 0.05:
            print("%s %s %s: the 1-rank image shows almost nothing" % (ref_tag, mode, camera))
            failed = True
rows = []
for tag, ref_tag, label in configs:
    work = json.load(open(os.path.join(out, tag + "_work.json")))
    frame = work["frames"][0]  # Front To Back, perspective
    ranks = frame["ranks"]
    groups = ranks[0]["groups"]
    one_group = groups == 1
    for mode, camera in views:
        a = read_png(os.path.join(out, "%s_%s_%s.png" % (ref_tag, mode, camera)))
        b = read_png(os.path.join(out, "%s_%s_%s.png" % (tag, mode, camera)))
        diff = np.abs(a - b).max(axis=2)
        worst, share = int(diff.max()), float(np.mean(diff > 1))
        strict = mode == "FirstHit" or one_group
        bad = worst > 1 if strict else (worst > 3 or share > 0.02)
        print("%s %s %s: max %d/255, pixels over 1/255 %.3f %%%s"
              % (tag, mode, camera, worst, 100 * share, "  FAILED" if bad else ""))
        failed = failed or bad
    samples = [r["samples"] for r in ranks]
    rays = [r["rays"] for r in ranks]
    mean = sum(samples) / len(samples)
    balance = max(samples) / mean if mean > 0 else float("inf")
    ray_balance = max(rays) / (sum(rays) / len(rays)) if sum(rays) else float("inf")
    layout = "%d x %s" % (groups, "/".join(str(m) for m in sorted(
        {r["group"]: r["members"] for r in ranks}.values(), reverse=True)))
    points = max(r["points"] for r in ranks)
    memory = max(r["memory_kib"] for r in ranks)
    rows.append((label, layout, balance, ray_balance, points, memory, samples))
    if tag in ("np4k1",) and balance < 2:
        print("%s: the skewed scene should load one rank far more (max/mean %.2f)" % (tag, balance))
        failed = True
    # (With even content the automatic layout keeps one piece per rank, the least memory; its
    # work then varies with the view as data parallelism does, so it is reported, not bounded.)
    if tag in ("np4k0", "np4k4", "np3k3") and balance > 1.2:
        print("%s: max/mean work %.2f over 1.2" % (tag, balance))
        failed = True
# Fixed sizes give fixed layouts; with even content the automatic layout keeps one piece per
# rank (the least memory), with skewed content it replicates.
expect = {"np4k2": (2, 2), "np4k4": (1, 4), "np3k3": (1, 3), "np4k1": (4, 1), "np3k1": (3, 1),
          "np4k0even": (4, 1)}
for tag, (groups, members) in expect.items():
    r = json.load(open(os.path.join(out, tag + "_work.json")))["frames"][0]["ranks"]
    if r[0]["groups"] != groups or any(x["members"] != members for x in r):
        print("%s: layout %s, expected %d groups of %d" % (tag, r, groups, members))
        failed = True
with open(os.path.join(out, "load-balance.md"), "w") as f:
    f.write("| configuration | groups x ranks per group | max/mean samples | max/mean rays "
            "| voxels per rank (max) | voxel memory per rank (KiB, max) | samples per rank |\n")
    f.write("|---|---|---|---|---|---|---|\n")
    for label, layout, balance, ray_balance, points, memory, samples in rows:
        f.write("| %s | %s | %.2f | %.2f | %d | %d | %s |\n" % (
            label, layout, balance, ray_balance, points, memory, " ".join(map(str, samples))))
print(open(os.path.join(out, "load-balance.md")).read())
print("FAILED" if failed else "ok")
sys.exit(1 if failed else 0)
