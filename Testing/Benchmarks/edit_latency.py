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

import numpy as np  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume, vtkVolumeProperty)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401


def field(n):
    """A smooth uint8 field, built slab by slab (numpy temporaries stay small at 512^3)."""
    v = np.empty((n, n, n), np.uint8)
    x = np.linspace(-1, 1, n, dtype=np.float32)
    for k in range(n):
        r = np.sqrt(x[None, :] ** 2 + x[:, None] ** 2 + x[k] ** 2)
        f = 0.5 + 0.5 * np.sin(9 * r) * np.cos(5 * x[None, :])
        v[k] = (255 * np.clip(f * (r < 1), 0, 1)).astype(np.uint8)
    return v


def run(n):
    values = field(n)
    image = vtkImageData()
    image.SetDimensions(n, n, n)
    array = numpy_to_vtk(values.reshape(-1), deep=1)
    array.SetName("values")
    image.GetPointData().SetScalars(array)
    voxels = vtk_to_numpy(array).reshape(n, n, n)  # the array's own memory, [z, y, x]
    del values

    ctf = vtkColorTransferFunction()
    ctf.AddRGBPoint(0, 0.1, 0.2, 0.9)
    ctf.AddRGBPoint(255, 1.0, 0.5, 0.1)
    otf = vtkPiecewiseFunction()
    otf.AddPoint(0, 0.0)
    otf.AddPoint(150, 0.0)
    otf.AddPoint(255, 0.3)
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetInterpolationTypeToLinear()
    ren = vtkRenderer()
    rw = vtkRenderWindow()
    rw.SetSize(args.image, args.image)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    rw.Render()  # the context exists before the first frame
    mapper = vtkOctreeVolumeMapper()
    mapper.SetInputData(image)
    volume = vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren.AddVolume(volume)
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
