"""Run inside the ParaView GUI: paraview --dr --script=TestGUI.py --exit (under Xvfb).

Loads the plugin (path in OCTREEVOLUME_PLUGIN), opens a Wavelet, switches it to "Octree Volume"
through the representation type (what the Representation combo box does), saves a screenshot
(OCTREEVOLUME_GUI_OUT) and checks it. Exit status 0 on success; print() output is lost with
os._exit, so the result goes to stderr.
"""
import os
import sys
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403
    sys.path.insert(0, os.path.dirname(os.environ["OCTREEVOLUME_TEST_DIR"] + "/x"))
    import ovimages
    LoadPlugin(os.environ["OCTREEVOLUME_PLUGIN"], remote=False, ns=globals())
    src = Wavelet()
    v = GetActiveViewOrCreate("RenderView")
    v.OrientationAxesVisibility = 0
    v.UseFXAA = 0
    d = Show(src, v)
    d.SetRepresentationType("Octree Volume")
    available = d.GetProperty("Representation").Available
    ColorBy(d, ("POINTS", "RTData"))
    d.RescaleTransferFunctionToDataRange(True)
    v.ResetCamera()
    GetActiveCamera().Azimuth(30)
    Render(v)
    out = os.environ["OCTREEVOLUME_GUI_OUT"]
    SaveScreenshot(out, v, ImageResolution=[400, 400])
    arr = ovimages.read_png(out)
    share = ovimages.visible(arr, background=tuple(int(255 * c) for c in v.Background), level=12)
    ok = "Octree Volume" in available and share > 0.15
    os.write(2, ("GUI: representation types %s; %.1f %% of the screenshot shows the volume\n"
                 % (available, 100 * share)).encode())
    os._exit(0 if ok else 1)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
