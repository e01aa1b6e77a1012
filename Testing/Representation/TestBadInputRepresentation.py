"""Bad input through the "Octree Volume" representation in pvpython (builtin session).

Usage: pvpython TestBadInputRepresentation.py <plugin.so> <case> <out dir>

A wavelet shown as "Octree Volume" beside a sphere shown as Surface. After a good frame the case
breaks the volume's input (or its transfer functions) and renders several frames: ParaView must
print exactly one error with the expected text (nothing else), the volume must draw nothing while
the sphere renders as before, and once the input is good again the first frame comes back.
"""
import math
import os
import sys
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
from ovtest import check, finish  # noqa: E402

FRAMES = 3



GOOD_SCRIPT = """
import numpy as np
from vtkmodules.vtkCommonCore import vtkStringArray
from vtkmodules.util.numpy_support import numpy_to_vtk
out = self.GetOutputDataObject(0)
out.ShallowCopy(self.GetInputDataObject(0, 0))
n = out.GetNumberOfPoints()
names = vtkStringArray()
names.SetName('names')
names.SetNumberOfValues(n)
for i in range(n):
    names.SetValue(i, 'abc'[i % 3])
out.GetPointData().AddArray(names)
five = numpy_to_vtk(np.ones((n, 5), dtype=np.float32), deep=1)
five.SetName('five')
out.GetPointData().AddArray(five)
"""

try:
    from paraview.simple import *  # noqa: F401,F403
    import numpy as np
    import ovtest

    plugin, case, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())

    messages = ovtest.Messages()
    errors, warnings = messages.errors, messages.warnings

    v = ovtest.new_view(160)
    src = Wavelet()
    src.WholeExtent = [-8, 8, -8, 8, -8, 8]
    pf = ProgrammableFilter(Input=src)
    pf.Script = GOOD_SCRIPT
    d = Show(pf, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    lut = GetColorTransferFunction("RTData")
    lut.RescaleTransferFunction(37.0, 277.0)
    otf = GetOpacityTransferFunction("RTData")
    otf.Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.6, 0.5, 0]
    sphere = Sphere(Center=[15, 0, 0], Radius=4, ThetaResolution=24, PhiResolution=24)
    sd = Show(sphere, v)
    sd.ColorArrayName = ["POINTS", ""]
    sd.DiffuseColor = [1.0, 0.9, 0.3]
    v.CameraPosition = [6, 0, 60]
    v.CameraFocalPoint = [6, 0, 0]
    v.CameraViewUp = [0, 1, 0]
    v.CameraViewAngle = 30

    count = [0]

    def shot():
        Render(v)
        count[0] += 1
        path = os.path.join(out, "%s_%d.png" % (case, count[0]))
        SaveScreenshot(path, v)
        return ovtest.read_png(path)

    # Regions (rows from the bottom, columns): the volume spans x in [-8, 8] (columns about
    # 10..90), the sphere x in [11, 19] (about 105..145).
    VOLUME = (slice(60, 100), slice(25, 75))
    SPHERE = (slice(72, 88), slice(115, 135))

    good = shot()
    check(not errors and not warnings, "the good frame printed %s" % (errors + warnings))
    check(ovtest.visible(good[VOLUME]) > 0.5, "good volume not visible")
    check(ovtest.visible(good[SPHERE]) > 0.9, "sphere not visible")

    saved_points = list(otf.Points)
    saved_rgb = list(lut.RGBPoints)

    def restore_input():
        pf.Script = GOOD_SCRIPT
        ColorBy(d, ("POINTS", "RTData"))
        lut.RGBPoints = saved_rgb  # ColorBy may have rescaled the maps
        otf.Points = saved_points

    if case == "string_array":
        expected = "point array 'names' is a vtkStringArray of string, not numeric"
        ColorBy(d, ("POINTS", "names"))
        restore = restore_input
    elif case == "components5":
        expected = "array 'five' has 5 components of type float"
        ColorBy(d, ("POINTS", "five"))
        restore = restore_input
    elif case == "zero_extent":
        expected = "the input image has no points: its extent"
        # What a broken reader or filter might hand on: an extent with no points in z, its
        # (empty) arrays kept. (An extent empty on every axis is ParaView's "no data here",
        # drawn silently: TestRepresentation.empty.)
        pf.Script = GOOD_SCRIPT + (
            "rt = out.GetPointData().GetArray('RTData').NewInstance()\n"
            "rt.SetName('RTData')\n"
            "out.Initialize()\n"
            "out.SetExtent(-8, 8, -8, 8, 0, -1)\n"
            "out.GetPointData().SetScalars(rt)\n")
        restore = restore_input
    elif case == "spacing_zero":
        expected = "the input image's spacing (1, 0, 1) is invalid"
        pf.Script = GOOD_SCRIPT + "out.SetSpacing(1, 0, 1)\n"
        restore = restore_input
    elif case == "opacity_no_points":
        expected = "the scalar opacity function has no points"
        otf.Points = []

        def restore():
            otf.Points = saved_points
    elif case == "color_no_points":
        expected = "the colour transfer function has no points"
        lut.RGBPoints = []

        def restore():
            lut.RGBPoints = saved_rgb
    else:
        raise RuntimeError("unknown case " + case)

    del errors[:], warnings[:]
    for _ in range(FRAMES):
        bad = shot()
    print("%s: errors %s, warnings %s" % (case, errors, warnings))
    check(len(errors) == 1, "%d errors instead of one" % len(errors))
    check(not [e for e in errors if expected not in e], "expected %r in every error" % expected)
    check(not warnings, "warnings: %s" % warnings)
    check(ovtest.visible(bad[VOLUME]) < 0.01, "the volume drew something")
    check(ovtest.rmse(bad[SPHERE], good[SPHERE]) < 1.0, "the sphere changed")

    restore()
    del errors[:], warnings[:]
    again = shot()
    check(not errors and not warnings, "good input again printed %s" % (errors + warnings))
    e = ovtest.rmse(again, good)
    print("%s: good input again, RMSE %.3f against the first frame" % (case, e))
    check(e < 0.5, "the volume does not come back (RMSE %.3f)" % e)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)

finish(os._exit)
