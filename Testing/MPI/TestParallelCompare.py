"""Compares the images TestParallelRender.py wrote for several rank counts with the 1-rank ones.

Usage: pvpython TestParallelCompare.py <out dir> <reference tag> <tag>...

Every scene of every rank count must equal the 1-rank image within 1/255 in every channel of
every pixel, and every multi-rank frame must have been composited exactly (the compositor says
so; a silent fallback to IceT's 8-bit blend would mostly pass the image check too, at 2-3/255).
The 1-rank images must show the volume. Writes <out>/parallel-cost.md: the compositor's time
(communication and blending, the root's, casting excluded) and the bytes the root received per
frame.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402

out, ref, tags = sys.argv[1], sys.argv[2], sys.argv[3:]
with open(os.path.join(out, "%s_frames.json" % ref)) as f:
    scenes = sorted(json.load(f))
ovtest.check(len(scenes) >= 26, "only %d scenes rendered" % len(scenes))
rows = []
for tag in tags:
    with open(os.path.join(out, "%s_frames.json" % tag)) as f:
        frames = json.load(f)
    worst_scene, worst = None, -1
    for scene in scenes:
        a = ovtest.read_png("%s/%s_%s.png" % (out, ref, scene))
        if tag == tags[0]:
            ovtest.check(ovtest.visible(a) > 0.05,
                           "%s: the 1-rank image shows almost nothing" % scene)
        b = ovtest.read_png("%s/%s_%s.png" % (out, tag, scene))
        diff = np.abs(a - b).max(axis=2)
        print("%-36s %s vs %s: max %d/255, RMSE %.3f, pixels over 1/255: %d" % (
            scene, tag, ref, diff.max(), ovtest.rmse(a, b), int(np.sum(diff > 1))))
        ovtest.check(diff.max() <= 1, "%s %s: max difference %d/255" % (scene, tag, diff.max()))
        frame = frames.get(scene, {})
        ovtest.check(frame.get("exact", False),
                       "%s %s: not composited exactly (%s)" % (scene, tag, frame.get("reason")))
        if diff.max() > worst:
            worst_scene, worst = scene, int(diff.max())
    exchange = [frames[s]["exchange_s"] for s in scenes if s in frames]
    received = [frames[s]["received_bytes"] for s in scenes if s in frames]
    rows.append("| %s | %d/255 (%s) | %.1f | %.1f | %.0f |" % (
        tag, worst, worst_scene, 1e3 * float(np.median(exchange)), 1e3 * max(exchange),
        float(np.median(received)) / 1024))
with open(os.path.join(out, "parallel-cost.md"), "w") as f:
    f.write("| ranks | max difference to 1 rank (scene) | exchange ms per frame, median | max |"
            " KiB received by the root, median |\n|---|---|---|---|---|\n")
    f.write("\n".join(rows) + "\n")
print(open(os.path.join(out, "parallel-cost.md")).read())
ovtest.finish()
