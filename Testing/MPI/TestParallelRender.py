"""Renders the parallel test scenes with the "Octree Volume" representation under pvbatch.

Usage: mpirun -np N pvbatch TestParallelRender.py <plugin.so> <out dir> <tag>
Writes <out>/<tag>_<scene>.png for every scene and <out>/<tag>_frames.json (per scene: whether
the frame was composited exactly, else why not, and the compositor's cost on the root).
TestParallelCompare.py compares the rank counts.

Scenes: data from a Wavelet source and from a .vti file read back in pieces by
XMLImageDataReader (shaded, so that gradients at the pieces' faces matter), each in Front To
Back, Back To Front and First Hit, perspective and parallel, with and without an opaque sphere
in the volume; plus data from a legacy .vtk file, which ParaView reads on the first rank only
(the other ranks have an empty piece). FXAA is on, as in ParaView by default: the volume's own
silhouette is in view with nothing in front of it, so a smoothed silhouette would show.
Any failure exits non-zero at once (an uncaught exception would hang the MPI job).
"""
import json
import os
import sys
import time
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403

    plugin, out, tag = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())
    sys.path.insert(0, os.path.join(os.path.dirname(plugin), "python"))
    import octreevolume.OctreeVolumeRenderingParaView  # noqa: F401

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest

    SIZE = [200, 150]
    start = time.time()

    def wavelet_source():
        w = Wavelet()
        w.WholeExtent = [-24, 24, -20, 20, -16, 16]
        return w

    def file_source(kind):
        """The same field at another extent, written by this script (once) and read back."""
        path = os.path.join(out, "volume." + kind)
        if not os.path.exists(path):
            w = Wavelet()
            w.WholeExtent = [-20, 20, -18, 18, -14, 14] if kind == "vti" else [-12, 12] * 3
            # Inline binary: Debian 12's expat security updates (2.5.0-1+deb12u2 and later)
            # break VTK 9.2's reading of appended data, the XML writers' default.
            SaveData(path, proxy=w, **({"DataMode": "Binary"} if kind == "vti" else {}))
            Delete(w)
        if kind == "vti":
            return XMLImageDataReader(FileName=[path])
        return LegacyVTKReader(FileNames=[path])

    sources = {"wavelet": wavelet_source(), "vti": file_source("vti"), "vtk": file_source("vtk")}
    sphere = Sphere(Radius=9, Center=[8, 4, 3], ThetaResolution=40, PhiResolution=40)

    frames = {}
    # One view and one representation per source for all scenes (a new view per scene costs
    # seconds: a window, a context, shaders).
    v = ovtest.new_view(SIZE[0])
    v.ViewSize = SIZE
    v.UseFXAA = 1
    shown = {}
    for key, source in sources.items():
        d = Show(source, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("POINTS", "RTData"))
        d.EarlyTerminationOpacity = 0.999
        d.Shade = 1 if key == "vti" else 0
        d.Visibility = 0
        # (OV_EXACT=0: IceT's 8-bit path, for comparing costs by hand.)
        d.ExactParallelCompositing = int(os.environ.get("OV_EXACT", "1"))
        shown[key] = d
    GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
    otf = GetOpacityTransferFunction("RTData")
    sd = Show(sphere, v)
    sd.DiffuseColor = [0.9, 0.9, 0.9]
    sd.ColorArrayName = ["POINTS", ""]

    def render(name, key, mode, camera, surface):
        d = shown[key]
        for other in shown.values():
            other.Visibility = 1 if other is d else 0
        if mode == "First Hit":
            otf.Points = [37, 0, 0.5, 0, 277, 0.8, 0.5, 0]
            d.FirstHitOpacityThreshold = 0.3
        else:
            otf.Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.35, 0.5, 0]
        d.CompositingMode = mode
        sd.Visibility = 1 if surface else 0
        v.CameraParallelProjection = 1 if camera == "parallel" else 0
        ovtest.frame(v, 35, 25)
        Render(v)
        SaveScreenshot(os.path.join(out, "%s_%s.png" % (tag, name)), v)
        print(name, "%.1f s" % (time.time() - start), flush=True)
        c = d.GetClientSideObject().GetActiveRepresentation().GetCompositor()
        frames[name] = {"exact": bool(c.GetLastFrameExact()),
                        "reason": c.GetLastFallbackReason(),
                        "exchange_s": c.GetLastExchangeTime(), "cast_s": c.GetLastCastTime(),
                        "received_bytes": c.GetLastBytesReceived()}

    for src in ("wavelet", "vti"):
        for mode in ("Front To Back", "Back To Front", "First Hit"):
            for camera in ("perspective", "parallel"):
                for surface in (False, True):
                    name = "%s_%s_%s%s" % (src, mode.replace(" ", ""), camera,
                                           "_sphere" if surface else "")
                    render(name, src, mode, camera, surface)
    # ParaView reads legacy files on the first rank only: the others hold an empty piece.
    render("vtk_FrontToBack_perspective", "vtk", "Front To Back", "perspective", False)
    render("vtk_FirstHit_perspective", "vtk", "First Hit", "perspective", True)

    with open(os.path.join(out, "%s_frames.json" % tag), "w") as f:
        json.dump(frames, f, indent=1)
    print("rendered", tag, len(frames), "scenes")
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
