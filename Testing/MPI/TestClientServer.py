"""pvpython client: renders "Octree Volume" on a pvserver (or builtin), saves a screenshot.

Usage: pvpython TestClientServer.py <plugin.so> <out.png> [port [ReplicationGroupSize]]
With a port, connects to localhost:<port> and loads the plugin on both sides; without, renders
in builtin mode (the reference).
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
    if len(sys.argv) > 3:
        Disconnect()
    print("saved", out)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
