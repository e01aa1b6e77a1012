"""Compares the images TestParallelRender.py wrote for several rank counts with the 1-rank ones.

Usage: pvpython TestParallelCompare.py <out dir> <reference tag> <tag>...

Bounds, from measurement (Debian 12, ParaView 5.11, up to 4 ranks):
- translucent modes: at most 4/255 in any channel, and at most 2.5 % of the pixels more than
  1/255 off. The pieces sample on one grid (measured: the differences do not shrink with the
  sample distance), and the remaining error is IceT blending 8-bit images of the pieces: each
  piece's premultiplied colour is rounded before the blend, so pixels whose rays cross several
  pieces carry up to about half a level per piece.
- first hit: at most 1.5 % of the pixels more than 1/255 off. The hits themselves match (no seam
  at the piece boundaries); what differs is a one-pixel rim along the silhouettes, which the
  multi-rank image shows softened (not yet explained; see the issue notes).
"""
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


def read(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    d = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(d[1], d[0], -1)[:, :, :3]


out, ref, tags = sys.argv[1], sys.argv[2], sys.argv[3:]
failed = False
for scene in ("FrontToBack", "BackToFront", "FirstHit"):
    a = read("%s/%s_%s.png" % (out, ref, scene)).astype(int)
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
        bad = share > 0.015 if scene == "FirstHit" else (worst > 4 or share > 0.025)
        failed = failed or bad
print("FAILED" if failed else "ok")
sys.exit(1 if failed else 0)
