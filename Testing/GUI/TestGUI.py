"""Run inside the ParaView GUI: paraview --dr --script=TestGUI.py --exit (under Xvfb).

Loads the plugin (path in OCTREEVOLUME_PLUGIN), opens a Wavelet, switches it from Outline to
"Octree Volume" through the representation type (what the Representation combo box does),
checks that it got coloured by its point scalars (the plugin's GUI behaviour), saves a
screenshot (OCTREEVOLUME_GUI_OUT) and checks it. Exit status 0 on success; print() output is lost with
os._exit, so the result goes to stderr.
"""
import os
import sys
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403
    sys.path.insert(0, os.path.dirname(os.environ["OCTREEVOLUME_TEST_DIR"] + "/x"))
    import ovtest
    LoadPlugin(os.environ["OCTREEVOLUME_PLUGIN"], remote=False, ns=globals())
    src = Wavelet()
    v = GetActiveViewOrCreate("RenderView")
    v.OrientationAxesVisibility = 0
    v.UseFXAA = 0
    d = Show(src, v)
    d.SetRepresentationType("Outline")
    Render(v)
    # As the Representation combo box does; the plugin's GUI behaviour then colours by the
    # point scalars with ParaView's colour map, as for "Volume".
    d.SetRepresentationType("Octree Volume")
    available = d.GetProperty("Representation").Available
    colored = list(d.ColorArrayName) == ["POINTS", "RTData"] and d.LookupTable is not None
    v.ResetCamera()
    GetActiveCamera().Azimuth(30)
    Render(v)
    out = os.environ["OCTREEVOLUME_GUI_OUT"]
    SaveScreenshot(out, v, ImageResolution=[400, 400])
    arr = ovtest.read_png(out)
    share = ovtest.visible(arr, background=tuple(int(255 * c) for c in v.Background), level=12)
    ok = "Octree Volume" in available and share > 0.15 and colored
    os.write(2, ("GUI: representation types %s; coloured by %s; %.1f %% of the screenshot shows "
                 "the volume\n" % (available, list(d.ColorArrayName), 100 * share)).encode())
    os._exit(0 if ok else 1)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
