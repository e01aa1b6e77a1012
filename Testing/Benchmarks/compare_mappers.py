"""Frame times of vtkOctreeVolumeMapper against vtkFixedPointVolumeRayCastMapper, same run.

Usage: pvpython compare_mappers.py --python-dir <build>/python [--size 256] [--image 512]
       [--frames 5]
Scenes: a dense smooth field and sparse blobs (float32 point scalars). Each frame orbits the
camera by 7 degrees so nothing is cached; the first frame (octree build) is reported apart.
Prints a Markdown table. Timings are medians on whatever machine runs it; compare ratios.
"""
import argparse
import statistics
import sys
import time

p = argparse.ArgumentParser()
p.add_argument("--python-dir", required=True)
p.add_argument("--size", type=int, default=256)
p.add_argument("--image", type=int, default=512)
p.add_argument("--frames", type=int, default=5)
a = p.parse_args()
sys.path.insert(0, a.python_dir)

import numpy as np  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume, vtkVolumeProperty)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper  # noqa: E402


def image(values):
    img = vtkImageData()
    n = values.shape[0]
    img.SetDimensions(n, n, n)
    arr = numpy_to_vtk(np.ascontiguousarray(values, dtype=np.float32).reshape(-1), deep=1)
    img.GetPointData().SetScalars(arr)
    return img


def scenes(n):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32) / (n - 1)
    dense = 0.5 + 0.5 * np.sin(5.1 * x + 1.3) * np.cos(4.3 * y - 0.7) * np.sin(3.7 * z + 2.1)
    rng = np.random.default_rng(7)
    sparse = np.zeros_like(dense)
    for _ in range(12):
        c = rng.uniform(0.1, 0.9, 3)
        r = 0.055
        sparse = np.maximum(sparse, np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / r ** 2))
    return (("dense", dense, [(0, 0.002), (0.5, 0.01), (1, 0.05)]),
            ("sparse blobs", sparse, [(0, 0), (0.5, 0), (1, 0.3)]))


def run(mapper, data, opacity_points):
    ctf = vtkColorTransferFunction()
    ctf.AddRGBPoint(0, 0.1, 0.2, 0.8)
    ctf.AddRGBPoint(0.5, 0.3, 0.9, 0.4)
    ctf.AddRGBPoint(1, 1, 0.3, 0.1)
    otf = vtkPiecewiseFunction()
    for v, o in opacity_points:
        otf.AddPoint(v, o)
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetInterpolationTypeToLinear()
    mapper.SetInputData(data)
    vol = vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren = vtkRenderer()
    ren.AddVolume(vol)
    rw = vtkRenderWindow()
    rw.SetSize(a.image, a.image)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Elevation(20)
    cam.OrthogonalizeViewUp()
    times = []
    for f in range(a.frames + 1):
        cam.Azimuth(7)
        t0 = time.perf_counter()
        rw.Render()
        times.append(1000 * (time.perf_counter() - t0))
    return times[0], statistics.median(times[1:])


print("%d^3 float32 point scalars, %dx%d window, sample distance 1 voxel, median of %d frames"
      % (a.size, a.image, a.image, a.frames))
print()
print("| scene | mapper | first frame ms | median frame ms | speed-up |")
print("|---|---|---|---|---|")
for name, values, op in scenes(a.size):
    data = image(values)
    fp = vtkFixedPointVolumeRayCastMapper()
    fp.SetSampleDistance(1.0)
    fp.SetAutoAdjustSampleDistances(0)
    fp.SetImageSampleDistance(1.0)
    ov = vtkOctreeVolumeMapper()
    ov.SetSampleDistance(1.0)
    ov.SetAutoAdjustImageSampleDistance(False)
    r_fp = run(fp, data, op)
    r_ov = run(ov, data, op)
    print("| %s | vtkFixedPointVolumeRayCastMapper | %.0f | %.0f | 1.00 |" % (name, r_fp[0], r_fp[1]))
    print("| %s | vtkOctreeVolumeMapper | %.0f | %.0f | %.2f |" % (name, r_ov[0], r_ov[1], r_fp[1] / r_ov[1]))
    sys.stdout.flush()
