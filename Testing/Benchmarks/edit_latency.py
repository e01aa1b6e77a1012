"""Edit-to-frame latency of vtkOctreeVolumeMapper: paint into a volume, render the next frame.

Usage: pvpython edit_latency.py --python-dir DIR [--sizes 256 512] [--image 512] [--edits 10]
       [--radius 6] [--quick]

For each size, a uint8 volume (a smooth field, half of it transparent under the opacity
function) is rendered into a plain VTK window. Then, `--edits` times, a ball of `--radius`
voxels is painted into the array's memory at a random place, VoxelsModified() is given its
bounding box, and the next frame is rendered: that frame's time is the edit-to-frame latency.
The same edits are then made the other way, by calling Modified() on the array alone (what an
application without VoxelsModified does: the octree is rebuilt). Prints, per size, the median
frame of each kind with the mapper's octree stage, and an ordinary frame (camera turned, no edit)
for scale. `--quick` (CTest, label benchmark) runs 48^3 into 64^2 with two edits so that the
example never rots; timings are never checked.
"""
import argparse
import os
import statistics
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("--python-dir", required=True)
parser.add_argument("--sizes", type=int, nargs="+", default=[256, 512])
parser.add_argument("--image", type=int, default=512)
parser.add_argument("--edits", type=int, default=10)
parser.add_argument("--radius", type=int, default=6)
parser.add_argument("--quick", action="store_true")
args = parser.parse_args()
if args.quick:
    args.sizes, args.image, args.edits, args.radius = [48], 64, 2, 3
sys.path.insert(0, args.python_dir)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))

import numpy as np  # noqa: E402
import ovtest  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402


def run(n):
    image = ovtest.image_from(ovtest.ripple_field(n))
    array = image.GetPointData().GetScalars()
    voxels = vtk_to_numpy(array).reshape(n, n, n)  # the array's own memory, [z, y, x]
    ren, rw = ovtest.render_window(args.image)
    rw.Render()  # the context exists before the first frame
    prop = ovtest.scalar_property(0, 255, opacity=0.3, threshold=150 / 255)
    mapper = vtkOctreeVolumeMapper()
    ren.AddVolume(ovtest.volume_of(image, prop, mapper))
    ren.ResetCamera()
    ren.GetActiveCamera().Azimuth(20)
    ren.GetActiveCamera().Elevation(15)
    ren.ResetCameraClippingRange()

    def frame():
        t = time.perf_counter()
        rw.Render()
        return 1000 * (time.perf_counter() - t), 1000 * mapper.GetLastStageTime(mapper.OctreeStage)

    first, first_octree = frame()
    ren.GetActiveCamera().Azimuth(3)
    ordinary, _ = frame()
    rng = np.random.default_rng(1)
    r = args.radius
    ball = np.add.outer(np.add.outer(np.arange(-r, r + 1) ** 2, np.arange(-r, r + 1) ** 2),
                        np.arange(-r, r + 1) ** 2) <= r * r

    def paint(value):
        c = rng.integers(r, n - r, 3)
        box = voxels[c[2] - r:c[2] + r + 1, c[1] - r:c[1] + r + 1, c[0] - r:c[0] + r + 1]
        box[ball] = value
        return (c[0] - r, c[0] + r, c[1] - r, c[1] + r, c[2] - r, c[2] + r)

    incremental, incremental_octree = [], []
    for e in range(args.edits):
        mapper.VoxelsModified(*paint(255 if e % 2 == 0 else 0))
        t, o = frame()
        incremental.append(t)
        incremental_octree.append(o)
    rebuild, rebuild_octree = [], []
    for e in range(max(1, args.edits // 3)):
        paint(255 if e % 2 == 0 else 0)
        array.Modified()
        t, o = frame()
        rebuild.append(t)
        rebuild_octree.append(o)
    print("%4d^3 uint8 into %d^2, ball of radius %d (%d voxels) per edit:" % (
        n, args.image, r, int(ball.sum())))
    print("  first frame %8.0f ms (octree %.0f ms), ordinary frame %6.0f ms" % (
        first, first_octree, ordinary))
    print("  edit -> frame with VoxelsModified   median %6.0f ms (octree update %.1f ms), %d edits"
          % (statistics.median(incremental), statistics.median(incremental_octree),
             len(incremental)))
    print("  edit -> frame with Modified() only  median %6.0f ms (octree rebuild %.0f ms), %d edits"
          % (statistics.median(rebuild), statistics.median(rebuild_octree), len(rebuild)))
    print("  builds %d, updates %d (%d voxels)" % (
        mapper.GetNumberOfOctreeBuilds(), mapper.GetNumberOfOctreeUpdates(),
        mapper.GetNumberOfUpdatedVoxels()))
    sys.stdout.flush()
    if mapper.GetNumberOfOctreeUpdates() != len(incremental):
        print("FAIL: an edit rebuilt the octree")
        sys.exit(1)


print("load:", os.popen("uptime").read().strip())
for size in args.sizes:
    run(size)
