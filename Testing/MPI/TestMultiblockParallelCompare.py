"""Compares the images TestMultiblockParallel.py rendered on 1 and on N ranks: every pixel
within 1/255 and 0.01/255 RMSE (measured: identical; one rank on adaptive leaf steps, more
ranks on fixed steps would differ by 0.056/255), the blocks spread over the ranks (the first rank holds fewer
than all 6) and the translucent frames composited exactly.

Usage: pvpython TestMultiblockParallelCompare.py <out dir> <rank count>...
"""
import json
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402
from ovtest import check, finish  # noqa: E402

out, counts = sys.argv[1], [int(n) for n in sys.argv[2:]]
for mode in ("Front To Back", "Back To Front", "First Hit"):
    name = mode.replace(" ", "_")
    ref = ovtest.read_png(os.path.join(out, "np1_%s.png" % name))
    check(ovtest.visible(ref) > 0.1, "%s: nothing visible on one rank" % mode)
    for n in counts:
        with open(os.path.join(out, "np%d_frames.json" % n)) as f:
            frame = json.load(f)[mode]
        img = ovtest.read_png(os.path.join(out, "np%d_%s.png" % (n, name)))
        e, d = ovtest.rmse(img, ref), int(np.abs(img - ref).max())
        print("%s, %d ranks vs 1: RMSE %.3f, max %d; first rank's leaves %d, exact %s"
              % (mode, n, e, d, frame["leaves"], frame["exact"]))
        check(d <= 1 and e <= 0.01, "%s: %d ranks differ from one (RMSE %.3f, max %d/255)"
              % (mode, n, e, d))
        if n > 1:
            check(frame["leaves"] < 6, "%s, %d ranks: the first rank holds all blocks" % (mode, n))
            if mode != "First Hit":
                check(frame["exact"], "%s, %d ranks: not composited exactly" % (mode, n))
finish()
