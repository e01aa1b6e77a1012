"""Adaptive steps of "Octree Volume" in ParaView (pvbatch, 1 or more ranks) on a dense field:
the samples all ranks took, the frame time, and the image against the plain
vtkOctreeVolumeMapper's adaptive image of the whole dataset (same data, property and camera).

Usage: [mpirun -np N] pvbatch --symmetric piece_steps.py <plugin.so> [--size 128] [--image 400]
       [--frames 5] [--opacity 0.05] [--out DIR] [--quick]
(--symmetric: every rank runs the script, so that the samples can be summed over the ranks.)

A wavelet of size^3 points (RTData 37-277 at size 128) through a gentle opacity ramp (0 to
`opacity` over the range): a dense field on which the lengthened steps apply nearly everywhere.
For AdaptiveSteps off and on: one frame to settle, then `frames` frames with the camera turned 3
degrees before each (median wall time on rank 0, rank 0's CPU time, every rank's samples
summed; rank 0's mapper stages, median ms); then the first camera again for the RMSE against the plain mapper (rank 0 renders the
whole wavelet itself). Prints one line per setting. `--quick` (CTest, label benchmark; pvpython,
one rank) renders 40^3 into 96^2 with 2 frames and fails unless AdaptiveSteps takes the piece
steps, fewer samples than fixed steps, and the plain mapper's image within 1/255 RMSE (timings
unchecked).
"""
import argparse
import os
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("plugin")
parser.add_argument("--size", type=int, default=128)
parser.add_argument("--image", type=int, default=400)
parser.add_argument("--frames", type=int, default=5)
parser.add_argument("--opacity", type=float, default=0.05)
parser.add_argument("--out", default="")
parser.add_argument("--quick", action="store_true")
args = parser.parse_args()
if args.quick:
    args.size, args.image, args.frames = 40, 96, 2

from paraview.simple import *  # noqa: E402,F401,F403
from paraview import servermanager  # noqa: E402
from vtkmodules.vtkCommonCore import vtkDoubleArray  # noqa: E402
from vtkmodules.vtkParallelCore import vtkCommunicator  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkLight, vtkVolumeProperty  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402

LoadPlugin(args.plugin, remote=False, ns=globals())
sys.path.insert(0, os.path.join(os.path.dirname(args.plugin), "python"))
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
import octreevolume.OctreeVolumeRenderingParaView  # noqa: E402,F401

controller = servermanager.vtkProcessModule.GetProcessModule().GetGlobalController()
rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
lo, hi = -(args.size // 2), args.size - args.size // 2 - 1
w = Wavelet()
w.WholeExtent = [lo, hi, lo, hi, lo, hi]
v = ovtest.new_view(args.image)
d = Show(w, v)
d.SetRepresentationType("Octree Volume")
ColorBy(d, ("POINTS", "RTData"))
GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 277, args.opacity, 0.5, 0]
ovtest.frame(v)
Render(v)
camera = GetActiveCamera()
start = [camera.GetPosition(), camera.GetFocalPoint(), camera.GetViewUp()]


def total(value):
    """The sum of `value` over the ranks."""
    send, recv = vtkDoubleArray(), vtkDoubleArray()
    send.InsertNextValue(float(value))
    recv.SetNumberOfValues(1)
    controller.AllReduce(send, recv, vtkCommunicator.SUM_OP)
    return recv.GetValue(0)


def plain(prop):
    """The plain mapper's adaptive image of the whole wavelet under the view's camera."""
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(lo, hi, lo, hi, lo, hi)
    src.Update()
    ren, rw = ovtest.render_window(args.image, background=(0.1, 0.1, 0.15))
    m = vtkOctreeVolumeMapper()
    m.SetAdaptiveSteps(1)
    m.SetScalarModeToUsePointFieldData()
    m.SelectScalarArray("RTData")
    # The functions only: DeepCopy would ask the view's property for a gradient opacity function,
    # which creates one there, and its later frames would then compute gradients.
    p = vtkVolumeProperty()
    p.SetColor(prop.GetRGBTransferFunction(0))
    p.SetScalarOpacity(prop.GetScalarOpacity(0))
    p.SetScalarOpacityUnitDistance(prop.GetScalarOpacityUnitDistance(0))
    p.SetInterpolationType(prop.GetInterpolationType())
    ren.AddVolume(ovtest.volume_of(src.GetOutput(), p, m))
    ren.GetActiveCamera().DeepCopy(v.GetClientSideObject().GetActiveCamera())
    ren.ResetCameraClippingRange()
    lights = v.GetClientSideObject().GetRenderer().GetLights()
    lights.InitTraversal()
    for _ in range(lights.GetNumberOfItems()):
        light = vtkLight()
        light.DeepCopy(lights.GetNextItem())
        ren.AddLight(light)
    arr, _ = ovtest.capture(rw)
    return arr, m.GetLastSamples()


rep = d.GetClientSideObject().GetActiveRepresentation()
mapper = rep.GetOctreeMapper()
out = args.out or os.getcwd()
os.makedirs(out, exist_ok=True)
reference = None
results = {}
for adaptive in (0, 1):
    d.AdaptiveSteps = adaptive
    camera.SetPosition(start[0])
    camera.SetFocalPoint(start[1])
    camera.SetViewUp(start[2])
    Render(v)
    walls, cpus, samples, rays = [], [], [], []
    stages = [[] for _ in range(vtkOctreeVolumeMapper.GetNumberOfStages())]
    for _ in range(args.frames):
        camera.Azimuth(3)
        t0, c0 = time.perf_counter(), time.process_time()
        Render(v)
        walls.append(1000 * (time.perf_counter() - t0))
        cpus.append(1000 * (time.process_time() - c0))
        samples.append(total(mapper.GetLastSamples()))
        rays.append(total(mapper.GetLastRaysCast()))
        for s, times in enumerate(stages):
            times.append(1000 * mapper.GetLastStageTime(s))
    camera.SetPosition(start[0])
    camera.SetFocalPoint(start[1])
    camera.SetViewUp(start[2])
    Render(v)
    first = total(mapper.GetLastSamples())
    path = os.path.join(out, "piece_steps_np%d_adaptive%d.png" % (ranks, adaptive))
    SaveScreenshot(path, v, ImageResolution=[args.image, args.image])
    if rank == 0:
        shot = ovtest.read_png(path)
        if reference is None:
            reference, ref_samples = plain(rep.GetActor().GetProperty())
        results[adaptive] = (first, ovtest.rmse(shot, reference), mapper.GetLastUsedPieceSteps())
        walls.sort()
        cpus.sort()
        print("%d ranks, AdaptiveSteps %d: samples %.2fM (all ranks, first camera; plain mapper "
              "%.2fM), median frame %.0f ms wall, %.0f ms CPU on rank 0 (%d frames), RMSE vs the "
              "plain mapper's adaptive image %.3f, piece steps used %d" %
              (ranks, adaptive, first / 1e6, ref_samples / 1e6, walls[len(walls) // 2],
               cpus[len(cpus) // 2], args.frames, ovtest.rmse(shot, reference),
               mapper.GetLastUsedPieceSteps()))
        print("  per frame (all ranks): samples %s, rays %s" % (
            " ".join("%.2fM" % (x / 1e6) for x in samples), " ".join("%d" % x for x in rays)))
        print("  rank 0 stages (median ms): " + ", ".join(
            "%s %.1f" % (vtkOctreeVolumeMapper.GetStageName(s), sorted(t)[len(t) // 2])
            for s, t in enumerate(stages)))
        sys.stdout.flush()
if rank == 0 and args.quick:
    ok = (results[1][2] and results[1][0] < results[0][0] and results[1][1] <= 1.0
          and ovtest.visible(ovtest.read_png(path)) > 0.05)
    print("quick check: %s" % ("ok" if ok else "FAILED"))
    sys.stdout.flush()
    if not ok:
        os._exit(1)
