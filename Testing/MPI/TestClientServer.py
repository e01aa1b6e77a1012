"""pvpython client: renders "Octree Volume" on a pvserver (or builtin), saves screenshots.

Usage: pvpython TestClientServer.py <plugin.so> <out.png> [port [ReplicationGroupSize]]
With a port, connects to localhost:<port> and loads the plugin on both sides; without, renders
in builtin mode (the reference). Writes <out.png> (Front To Back) and <out>_FirstHit.png (First
Hit, an opaque sphere cutting into the volume) and <out>_MaxIntensity.png (maximum intensity
projection with the sphere).
"""
import os
import sys
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403
    plugin, out = sys.argv[1], sys.argv[2]
    if len(sys.argv) > 3:
        Connect("localhost", int(sys.argv[3]))
        LoadPlugin(plugin, remote=True, ns=globals())
    LoadPlugin(plugin, remote=False, ns=globals())
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest
    v = ovtest.new_view(300)
    v.RemoteRenderThreshold = 0  # render on the server
    w = Wavelet()
    w.WholeExtent = [-20, 20, -20, 20, -12, 12]
    d = Show(w, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.4, 0.5, 0]
    d.EarlyTerminationOpacity = 0.999
    if len(sys.argv) > 4:
        d.ReplicationGroupSize = int(sys.argv[4])
    v.ResetCamera()
    cam = GetActiveCamera()
    cam.Azimuth(30)
    cam.Elevation(20)
    cam.OrthogonalizeViewUp()
    v.ResetCamera()
    Render(v)
    SaveScreenshot(out, v)
    sphere = Sphere(Radius=9, Center=[8, 4, 3], ThetaResolution=40, PhiResolution=40)
    sd = Show(sphere, v)
    sd.DiffuseColor = [0.9, 0.9, 0.9]
    sd.ColorArrayName = ["POINTS", ""]
    d.CompositingMode = "First Hit"
    d.FirstHitOpacityThreshold = 0.3
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 277, 0.8, 0.5, 0]
    Render(v)
    SaveScreenshot(out.replace(".png", "_FirstHit.png"), v)
    # Maximum intensity projection (set past the property's domain), the sphere still there, an
    # opacity function zero at the top of the range: the ranks' pieces combine by the extreme.
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 150, 0.1, 0.5, 0,
                                                   215, 0.9, 0.5, 0, 277, 0, 0.5, 0]
    d.GetProperty("BlendMode").SetElement(0, 1)
    d.UpdateVTKObjects()
    Render(v)
    SaveScreenshot(out.replace(".png", "_MaxIntensity.png"), v)
    if len(sys.argv) > 3:
        Disconnect()
    print("saved", out)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
