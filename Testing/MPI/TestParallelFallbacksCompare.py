"""Checks the frames TestParallelFallbacks.py rendered on several ranks against the 1-rank run.

Usage: pvpython TestParallelFallbacksCompare.py <out dir> <reference tag> <tag>...
Every case rendered (the run ended, within the caller's time limit). Still frames composited
exactly equal the 1-rank image within 1/255, also after all the fallbacks ('again'); with
ExactParallelCompositing off the frame went to IceT (8-bit ordered blend: within 8/255); a
translucent surface made the view composite in order and the frame went to IceT; interactive
frames (with and without level of detail) show the volume; a hidden volume shows nothing; the
hardware selection passes went to IceT and the next still frame is exact again.
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402

out, ref, tags = sys.argv[1], sys.argv[2], sys.argv[3:]
check = ovtest.check
for tag in tags:
    with open(os.path.join(out, "%s_fallbacks.json" % tag)) as f:
        r = json.load(f)

    def image(t, case):
        return ovtest.read_png(os.path.join(out, "%s_%s.png" % (t, case)))

    def worst(case, against=None):
        return int(np.abs(image(ref, against or case) - image(tag, case)).max())

    for case in ("still", "exact_off", "ordered", "lod", "interactive", "hidden", "selection",
                 "again"):
        print("%s %-12s exact %d  %-60s %.2f s, max %d/255 vs 1 rank" % (
            tag, case, r[case]["exact"], r[case]["reason"], r[case]["seconds"], worst(case)))
    for case in ("still", "selection", "again"):
        check(r[case]["exact"], "%s %s: not exact (%s)" % (tag, case, r[case]["reason"]))
        check(worst(case, "still") <= 1, "%s %s: %d/255 off" % (tag, case, worst(case, "still")))
    check(not r["exact_off"]["exact"] and "is off" in r["exact_off"]["reason"],
          "%s exact_off: %s" % (tag, r["exact_off"]["reason"]))
    check(worst("exact_off") <= 8, "%s exact_off: %d/255 off" % (tag, worst("exact_off")))
    check(not r["ordered"]["exact"] and "ordered compositing" in r["ordered"]["reason"],
          "%s ordered: %s" % (tag, r["ordered"]["reason"]))
    for case in ("exact_off", "ordered", "lod", "interactive"):
        check(ovtest.visible(image(tag, case)) > 0.2, "%s %s shows no volume" % (tag, case))
    check(not r["hidden"]["exact"] and "hidden" in r["hidden"]["reason"],
          "%s hidden: %s" % (tag, r["hidden"]["reason"]))
    check(ovtest.visible(image(tag, "hidden")) < 0.001, "%s hidden: something shows" % tag)
    check(r["selection_pass"]["fallback_frames"] >= 1,
          "%s: the selection passes were not left to IceT" % tag)
ovtest.finish()
