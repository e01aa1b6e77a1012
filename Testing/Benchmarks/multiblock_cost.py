"""What splitting a volume into image blocks costs vtkOctreeVolumeMapper: the same field as one
vtkImageData and as a multiblock of k x k x k blocks sharing their faces' points, rendered into a
plain VTK window; prints the first frame (octree builds) and the median still frame (camera turned
3 degrees before each) with the cast and composite time, and the difference to the unsplit image.

Usage: pvpython multiblock_cost.py --python-dir DIR [--size 256] [--image 512] [--blocks 1 2 4]
       [--frames 5] [--quick]

`--quick` (CTest, label benchmark) runs 48^3 into 64^2 with 1 and 2 blocks per axis so that the
example never rots; timings are never checked.
"""
import argparse
import os
import statistics
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("--python-dir", required=True)
parser.add_argument("--size", type=int, default=256)
parser.add_argument("--image", type=int, default=512)
parser.add_argument("--blocks", type=int, nargs="+", default=[1, 2, 4])
parser.add_argument("--frames", type=int, default=5)
parser.add_argument("--quick", action="store_true")
args = parser.parse_args()
if args.quick:
    args.size, args.image, args.blocks, args.frames = 48, 64, [1, 2], 2
sys.path.insert(0, args.python_dir)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))

import numpy as np  # noqa: E402
import ovtest  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkMultiBlockDataSet  # noqa: E402
from vtkmodules.vtkImagingCore import vtkExtractVOI  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkVolume  # noqa: E402

n = args.size
whole = ovtest.image_from(ovtest.ripple_field(n))
prop = ovtest.scalar_property(0, 255, opacity=0.3, threshold=0.55)
reference = None
worst = 0.0
print("%d^3 uint8 ripple field into %d^2, front to back" % (n, args.image))
print("%-8s %8s %16s %17s %15s %8s" % ("blocks", "leaves", "first frame ms", "still frame ms",
                                        "cast+comp. ms", "RMSE"))
for k in args.blocks:
    if k == 1:
        data = whole
    else:
        data = vtkMultiBlockDataSet()
        cuts = [round(i * (n - 1) / k) for i in range(k + 1)]
        b = 0
        for z in range(k):
            for y in range(k):
                for x in range(k):
                    voi = vtkExtractVOI()
                    voi.SetInputData(whole)
                    voi.SetVOI(cuts[x], cuts[x + 1], cuts[y], cuts[y + 1], cuts[z], cuts[z + 1])
                    voi.Update()
                    leaf = vtkImageData()
                    leaf.ShallowCopy(voi.GetOutput())
                    data.SetBlock(b, leaf)
                    b += 1
    ren, rw = ovtest.render_window(args.image)
    m = vtkOctreeVolumeMapper()
    m.SetInputDataObject(0, data)
    vol = vtkVolume()
    vol.SetMapper(m)
    vol.SetProperty(prop)
    ren.AddVolume(vol)
    ovtest.standard_view(ren)
    t0 = time.perf_counter()
    rw.Render()
    first = 1000 * (time.perf_counter() - t0)
    still, cast = [], []
    for _ in range(args.frames):
        ren.GetActiveCamera().Azimuth(3)
        t0 = time.perf_counter()
        rw.Render()
        still.append(1000 * (time.perf_counter() - t0))
        cast.append(1000 * m.GetLastCastTime())
    for _ in range(args.frames):
        ren.GetActiveCamera().Azimuth(-3)
    img, _ = ovtest.capture(rw)
    if reference is None:
        reference = img.copy()
    worst = max(worst, ovtest.rmse(img, reference))
    print("%-8s %8d %16.0f %17.0f %15.0f %8.3f" % ("%dx%dx%d" % (k, k, k),
          max(1, m.GetLastNumberOfLeaves()), first, statistics.median(still),
          statistics.median(cast), ovtest.rmse(img, reference)))
# Timings are not checked; the pictures are: visible, and the blocks like the one image.
if ovtest.visible(reference) < 0.02 or worst > 0.5:
    print("FAIL: one image %.1f %% visible, blocks up to RMSE %.3f from it"
          % (100 * ovtest.visible(reference), worst))
    sys.exit(1)
