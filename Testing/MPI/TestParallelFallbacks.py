"""Frames the exact parallel compositing leaves to IceT (or has nothing to do in), under pvbatch.

Usage: mpirun -np N pvbatch TestParallelFallbacks.py <plugin.so> <out dir> <tag>
Writes <out>/<tag>_<case>.png and <out>/<tag>_fallbacks.json (per case: composited exactly or
not and why, the seconds the frame took). TestParallelFallbacksCompare.py checks them against the
1-rank run. Every case must render; a hang is caught by the caller's time limit.

Cases, in this order on one view (so that each also shows the state the previous one left):
  still         a still frame (the reference of the 'again' case)
  exact_off     ExactParallelCompositing off: IceT's ordered 8-bit blend of the pieces
  ordered       a translucent surface in the view: the view composites in order for it, the
                volume's frames go to IceT
  lod           an interactive frame with level of detail: the outline instead of the volume
  interactive   an interactive frame without LOD: IceT's reduced image (factor 2)
  hidden        the volume hidden
  selection     a hardware selection render (then a still frame)
  again         a still frame after all of that: exact again, equal to 'still'
"""
import json
import os
import sys
import time
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    from vtkmodules.vtkIOImage import vtkPNGWriter

    plugin, out, tag = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())
    sys.path.insert(0, os.path.join(os.path.dirname(plugin), "python"))
    import octreevolume.OctreeVolumeRenderingParaView  # noqa: F401

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest

    wavelet = Wavelet()
    wavelet.WholeExtent = [-24, 24, -20, 20, -16, 16]
    v = ovtest.new_view(200)
    v.ViewSize = [200, 150]
    d = Show(wavelet, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.35, 0.5,
                                                   0]
    d.EarlyTerminationOpacity = 0.999
    ovtest.frame(v, 35, 25)
    compositor = d.GetClientSideObject().GetActiveRepresentation().GetCompositor()
    results = {}

    def grab(name):
        """The window as the last frame left it (no re-render: interactive frames stay so)."""
        w2i = vtkWindowToImageFilter()
        w2i.SetInput(v.GetRenderWindow())
        w2i.ReadFrontBufferOff()
        w2i.ShouldRerenderOff()
        w2i.Update()
        writer = vtkPNGWriter()
        writer.SetFileName(os.path.join(out, "%s_%s.png" % (tag, name)))
        writer.SetInputConnection(w2i.GetOutputPort())
        writer.Write()

    def frame(name, interactive=False):
        start = time.time()
        if interactive:
            v.SMProxy.InteractiveRender()
        else:
            Render(v)
        seconds = time.time() - start
        grab(name)
        results[name] = {"exact": bool(compositor.GetLastFrameExact()),
                         "reason": compositor.GetLastFallbackReason(), "seconds": seconds}
        print("%-12s exact %d (%s) %.2f s" % (name, results[name]["exact"],
                                               results[name]["reason"], seconds), flush=True)

    frame("still")
    d.ExactParallelCompositing = 0
    frame("exact_off")
    d.ExactParallelCompositing = 1

    sphere = Sphere(Radius=9, Center=[8, 4, 3], ThetaResolution=16, PhiResolution=16)
    sd = Show(sphere, v)
    sd.Opacity = 0.5
    sd.ColorArrayName = ["POINTS", ""]
    frame("ordered")
    Hide(sphere, v)

    v.LODThreshold = 0.0
    v.UseOutlineForLODRendering = 1
    frame("lod", interactive=True)
    v.LODThreshold = 1e9
    v.ImageReductionFactor = 2
    frame("interactive", interactive=True)

    d.Visibility = 0
    frame("hidden")
    d.Visibility = 1

    fallbacks = compositor.GetNumberOfFallbackFrames()
    start = time.time()
    SelectSurfacePoints(Rectangle=[0, 0, 199, 149], View=v)
    results["selection_pass"] = {"fallback_frames": compositor.GetNumberOfFallbackFrames() -
                                 fallbacks, "seconds": time.time() - start}
    print("selection: %d fallback frames" % results["selection_pass"]["fallback_frames"],
          flush=True)
    ClearSelection()
    frame("selection")
    frame("again")

    with open(os.path.join(out, "%s_fallbacks.json" % tag), "w") as f:
        json.dump(results, f, indent=1)
    print("rendered", tag)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
