"""The stages of vtkOctreeVolumeMapper's frames: a first frame, ordinary frames and
transfer-function edits, with the time of each stage (vtkOctreeVolumeMapper::GetLastStageTime).

Usage: pvpython mapper_latency.py --python-dir DIR [--size 512] [--image 512] [--quick]

A uint8 volume (a smooth field, half of it transparent under the opacity function) is rendered
into a plain VTK window. Frames: the first (view, tables, octree build), three ordinary frames
(camera turned 7 degrees each), three edits of the opacity function that move where it becomes
non-zero (octree re-derived), two colour edits (octree kept). `--quick` (CTest, label benchmark)
runs 48^3 into 64^2; timings are never checked.
"""
import argparse
import os
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("--python-dir", required=True)
parser.add_argument("--size", type=int, default=512)
parser.add_argument("--image", type=int, default=512)
parser.add_argument("--quick", action="store_true")
args = parser.parse_args()
if args.quick:
    args.size, args.image = 48, 64
sys.path.insert(0, args.python_dir)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))

import ovtest  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402

n = args.size
image = ovtest.image_from(ovtest.ripple_field(n))
ren, rw = ovtest.render_window(args.image)
rw.Render()  # the context exists before the first frame
prop = ovtest.scalar_property(0, 255, opacity=0.3, threshold=150 / 255)
ctf, otf = prop.GetRGBTransferFunction(), prop.GetScalarOpacity()
mapper = vtkOctreeVolumeMapper()
ren.AddVolume(ovtest.volume_of(image, prop, mapper))
ren.ResetCamera()
ren.GetActiveCamera().Azimuth(20)
ren.GetActiveCamera().Elevation(15)
ren.ResetCameraClippingRange()
voxels = float(n) ** 3
print("%d^3 uint8 into %d^2; load: %s" % (n, args.image, os.popen("uptime").read().strip()))
print("%-20s %8s %8s  %s" % ("frame", "ms", "cast ms", "stages (ms)"))


def frame(label):
    t = time.perf_counter()
    rw.Render()
    ms = 1000 * (time.perf_counter() - t)
    stages = [1000 * mapper.GetLastStageTime(s) for s in range(mapper.GetNumberOfStages())]
    before_rays = sum(stages[:mapper.CastStage])
    print("%-20s %8.0f %8.0f  %s | before the rays %.0f ms = %.2f ns/voxel, of which octree "
          "%.2f ns/voxel" % (
              label, ms, stages[mapper.CastStage],
              " ".join("%s %.1f" % (mapper.GetStageName(s), v) for s, v in enumerate(stages)),
              before_rays, 1e6 * before_rays / voxels,
              1e6 * stages[mapper.OctreeStage] / voxels))
    sys.stdout.flush()
    return ms


frame("first")
for i in range(3):
    ren.GetActiveCamera().Azimuth(7)
    ren.ResetCameraClippingRange()
    frame("ordinary")
for i in range(3):
    ren.GetActiveCamera().Azimuth(7)
    ren.ResetCameraClippingRange()
    otf.RemoveAllPoints()  # opacity starts elsewhere: the octree is re-derived
    for point in ((0, 0.0), (150 + 5 * (i + 1), 0.0), (255, 0.3)):
        otf.AddPoint(*point)
    frame("opacity edit")
for i in range(2):
    ren.GetActiveCamera().Azimuth(7)
    ren.ResetCameraClippingRange()
    ctf.AddRGBPoint(200, 0.9, 0.1 * i, 0.8)  # colour only: the octree is kept
    frame("colour edit")
print("octree builds %d, re-derivations %d" % (
    mapper.GetNumberOfOctreeBuilds(), mapper.GetNumberOfOctreeReclassifications()))
