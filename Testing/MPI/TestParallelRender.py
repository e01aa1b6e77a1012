"""Renders scenes with the "Octree Volume" representation, under pvbatch on any number of ranks.

Usage: mpirun -np N pvbatch TestParallelRender.py <plugin.so> <out dir> <tag>
Writes <out>/<tag>_<scene>.png. TestParallelCompare.py compares the rank counts.
Any failure exits non-zero at once (an uncaught exception would hang the MPI job).
"""
import os
import sys
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403
    plugin, out, tag = sys.argv[1], sys.argv[2], sys.argv[3]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest

    def view():
        return ovtest.new_view(320)

    def camera(v, azimuth=35, elevation=25):
        ovtest.frame(v, azimuth, elevation)

    wavelet = Wavelet()
    wavelet.WholeExtent = [-24, 24, -20, 20, -16, 16]

    # Translucent modes: ordered compositing of the pieces.
    for mode in ("Front To Back", "Back To Front"):
        v = view()
        d = Show(wavelet, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("POINTS", "RTData"))
        lut = GetColorTransferFunction("RTData")
        lut.RescaleTransferFunction(37.0, 277.0)
        otf = GetOpacityTransferFunction("RTData")
        otf.Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.35, 0.5, 0]
        d.CompositingMode = mode
        d.EarlyTerminationOpacity = 0.999
        camera(v)
        Render(v)
        SaveScreenshot(os.path.join(out, "%s_%s.png" % (tag, mode.replace(" ", ""))), v)
        Delete(d)
        Delete(v)

    # First hit with an opaque surface cutting the volume and a point cloud: depth compositing.
    v = view()
    d = Show(wavelet, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    d.CompositingMode = "First Hit"
    d.FirstHitOpacityThreshold = 0.2
    otf = GetOpacityTransferFunction("RTData")
    otf.Points = [37, 0, 0.5, 0, 150, 0, 0.5, 0, 151, 1, 0.5, 0, 277, 1, 0.5, 0]
    sphere = Sphere(Radius=14, Center=[6, 0, 4], ThetaResolution=48, PhiResolution=48)
    sd = Show(sphere, v)
    sd.DiffuseColor = [0.9, 0.9, 0.9]
    sd.ColorArrayName = ["POINTS", ""]
    cloud = PointSource(NumberOfPoints=400, Radius=30, Center=[0, 0, 0])
    cd = Show(cloud, v)
    cd.SetRepresentationType("Points")
    cd.PointSize = 3
    cd.ColorArrayName = ["POINTS", ""]
    cd.DiffuseColor = [1.0, 0.8, 0.1]
    cd.AmbientColor = [1.0, 0.8, 0.1]
    camera(v, 20, 15)
    Render(v)
    SaveScreenshot(os.path.join(out, "%s_FirstHit.png" % tag), v)
    print("rendered", tag)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
