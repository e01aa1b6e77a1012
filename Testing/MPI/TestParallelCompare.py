"""Compares the images TestParallelRender.py wrote for several rank counts with the 1-rank ones.

Usage: pvpython TestParallelCompare.py <out dir> <reference tag> <tag>...

Bounds, from measurement (Debian 12, ParaView 5.11, up to 4 ranks, FXAA off):
- first hit: every channel of every pixel within 1/255 (measured: identical images);
- translucent modes: at most 3/255 in any channel and at most 2 % of the pixels more than
  1/255 off (measured 3/255 and 1.7 % on 4 ranks). The pieces sample on one grid (the
  differences do not shrink with the sample distance; the kernel's own test composites two
  pieces in floating point within 0.5/255), and what remains is IceT blending 8-bit images:
  each piece's premultiplied colour is rounded before the blend, so a pixel whose ray crosses k
  pieces carries up to about k/2 levels of rounding.
"""
import sys

import os

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
from ovtest import read_png as read  # noqa: E402


out, ref, tags = sys.argv[1], sys.argv[2], sys.argv[3:]
failed = False
for scene in ("FrontToBack", "BackToFront", "FirstHit"):
    a = read("%s/%s_%s.png" % (out, ref, scene))
    visible = float(np.mean(np.abs(a - np.array([25, 25, 38])).max(axis=2) > 8))
    if visible < 0.1:
        print("%s: the 1-rank image shows almost nothing (%.3f)" % (scene, visible))
        failed = True
    for tag in tags:
        b = read("%s/%s_%s.png" % (out, tag, scene)).astype(int)
        diff = np.abs(a - b).max(axis=2)
        worst = int(diff.max())
        share = float(np.mean(diff > 1))
        print("%s %s vs %s: max difference %d/255, pixels over 1/255: %.4f %%"
              % (scene, tag, ref, worst, 100 * share))
        bad = worst > 1 if scene == "FirstHit" else (worst > 3 or share > 0.02)
        failed = failed or bad
print("FAILED" if failed else "ok")
sys.exit(1 if failed else 0)
