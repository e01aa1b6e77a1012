"""Data parity with ParaView's "Volume": the same data, view, colour map and opacity drawn as
"Volume" (vtkSmartVolumeMapper, GPU path on Mesa) and as "Octree Volume", compared image to
image. One case per run (pvpython, builtin session).

Usage: pvpython TestParity.py <plugin.so> <case> <out dir>

Cases:
  vector_magnitude  a 3-component float array (Gradient of the wavelet) coloured by Magnitude
  vector_component  the same coloured by its X component
  rgba_points       4 unsigned char components as point data with Map Scalars off: colour
                    from components 0-2, opacity from component 3 through the opacity function
  separate_opacity  colour by one array, opacity by another (Use Separate Opacity Array)
  two_components    a 2-component array with Multi Components Mapping on: colour from the first
                    component, opacity from the second
  max_intensity     the maximum intensity projection
  transfer2d_gradient  a 2-D transfer function over RTData x its gradient magnitude (Use
                    Gradient as Y-Axis Array): a box at steep gradients highlights boundaries
  transfer2d_array  a 2-D transfer function over RTData x a second point array ('other')
"""
import os
import sys
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402
from ovtest import check, finish  # noqa: E402

# Extra arrays on the wavelet (programmable filter script): 'rgba' (4 x uint8: a colour ramp
# along x and y, alpha from RTData), 'pair' (2 x float32: a smooth field, and RTData).
ARRAYS_SCRIPT = """
import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
inp = self.GetInputDataObject(0, 0)
out = self.GetOutputDataObject(0)
out.ShallowCopy(inp)
rt = vtk_to_numpy(inp.GetPointData().GetArray('RTData')).astype(np.float64)
n = inp.GetNumberOfPoints()
dims = inp.GetDimensions()
i = np.arange(n) % dims[0]
j = (np.arange(n) // dims[0]) % dims[1]
k = np.arange(n) // (dims[0] * dims[1])
t = np.clip((rt - 37.0) / 240.0, 0, 1)
rgba = np.zeros((n, 4), np.uint8)
rgba[:, 0] = (255 * i / (dims[0] - 1)).astype(np.uint8)
rgba[:, 1] = (255 * j / (dims[1] - 1)).astype(np.uint8)
rgba[:, 2] = 140
rgba[:, 3] = (255 * t).astype(np.uint8)
a = numpy_to_vtk(rgba, deep=1)
a.SetName('rgba')
out.GetPointData().AddArray(a)
other = (0.5 + 0.5 * np.sin(k / 4.0) * np.cos(i / 5.0)).astype(np.float32)
pair = np.stack([other, rt.astype(np.float32)], axis=1)
p = numpy_to_vtk(np.ascontiguousarray(pair), deep=1)
p.SetName('pair')
out.GetPointData().AddArray(p)
o = numpy_to_vtk(other, deep=1)
o.SetName('other')
out.GetPointData().AddArray(o)
"""

# Bounds for the 2-D transfer function's cases, measured 2.43 (gradient: one-sided differences
# at the box faces here, half-sized in the GPU mapper's clamped texture) and 2.06 (array).
MAX_RMSE_2D = {"transfer2d_gradient": 3.5, "transfer2d_array": 3.5}

try:
    from paraview.simple import *  # noqa: F401,F403
    plugin, case, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())
    messages = ovtest.Messages()

    wavelet = Wavelet()
    wavelet.WholeExtent = [-20, 20, -20, 20, -20, 20]

    def parity(source, color_by, configure, max_rmse, name=None):
        """Draws `source` coloured by `color_by` as "Octree Volume" and as "Volume" in one view
        (configure(display) sets colour map, opacity and options), and compares."""
        name = name or case
        v = ovtest.new_view(240)
        d = Show(source, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, color_by)
        configure(d)
        ovtest.frame(v)
        shots = {}
        for rep in ("Octree Volume", "Volume"):
            d.SetRepresentationType(rep)
            Render(v)
            path = os.path.join(out, "%s_%s.png" % (name, rep.replace(" ", "_")))
            SaveScreenshot(path, v)
            shots[rep] = ovtest.read_png(path)
            share = ovtest.visible(shots[rep])
            print("%s as %s: %.1f %% of the view shows the volume" % (name, rep, 100 * share))
            check(share > 0.1, "%s as %s: nothing visible" % (name, rep))
        e = ovtest.rmse(shots["Octree Volume"], shots["Volume"])
        print("%s: Octree Volume vs Volume RMSE %.2f (bound %.1f)" % (name, e, max_rmse))
        check(e < max_rmse, "%s: Octree Volume differs from Volume (RMSE %.2f)" % (name, e))
        return d

    if case in ("vector_magnitude", "vector_component"):
        grad = Gradient(Input=wavelet)
        grad.ScalarArray = ["POINTS", "RTData"]
        grad.ResultArrayName = "grad"
        component = "Magnitude" if case == "vector_magnitude" else "X"

        def configure(d):
            lut = GetColorTransferFunction("grad")
            otf = GetOpacityTransferFunction("grad")
            if component == "Magnitude":
                lut.RescaleTransferFunction(0.0, 20.0)
                otf.Points = [0, 0, 0.5, 0, 6, 0, 0.5, 0, 20, 0.4, 0.5, 0]
            else:
                lut.RescaleTransferFunction(-15.0, 15.0)
                otf.Points = [-15, 0.4, 0.5, 0, -4, 0, 0.5, 0, 4, 0, 0.5, 0, 15, 0.4, 0.5, 0]
        # Measured 0.79 (magnitude), 1.00 (X): the GPU mapper's first-order sampling.
        parity(grad, ("POINTS", "grad", component), configure, 2.5)

    elif case in ("rgba_points", "separate_opacity", "two_components"):
        arrays = ProgrammableFilter(Input=wavelet)
        arrays.Script = ARRAYS_SCRIPT
        arrays.CopyArrays = 0
        if case == "rgba_points":
            def configure(d):
                d.MapScalars = 0
                otf = GetOpacityTransferFunction("rgba")
                otf.Points = [0, 0, 0.5, 0, 60, 0, 0.5, 0, 255, 0.5, 0.5, 0]
                d.ScalarOpacityFunction = otf
            parity(arrays, ("POINTS", "rgba"), configure, 1.2)  # measured 0.40
        elif case == "separate_opacity":
            def configure(d):
                lut = GetColorTransferFunction("other")
                lut.RescaleTransferFunction(0.0, 1.0)
                d.UseSeparateOpacityArray = 1
                d.OpacityArrayName = ["POINTS", "RTData"]
                otf = GetOpacityTransferFunction("other")
                otf.Points = [0, 0, 0.5, 0, 1, 0, 0.5, 0]  # unused: opacity from RTData below
                d.ScalarOpacityFunction = CreatePiecewiseFunction(
                    Points=[37, 0, 0.5, 0, 120, 0, 0.5, 0, 277, 0.4, 0.5, 0])
            parity(arrays, ("POINTS", "other"), configure, 1.2)  # measured 0.45
        else:
            def configure(d):
                d.MultiComponentsMapping = 1
                lut = GetColorTransferFunction("pair")
                lut.VectorMode = "Component"
                lut.VectorComponent = 0
                lut.RescaleTransferFunction(0.0, 1.0)
                d.ScalarOpacityFunction = CreatePiecewiseFunction(
                    Points=[37, 0, 0.5, 0, 120, 0, 0.5, 0, 277, 0.4, 0.5, 0])
            parity(arrays, ("POINTS", "pair", "X"), configure, 1.2)  # measured 0.45
    elif case == "max_intensity":
        def configure(d):
            GetOpacityTransferFunction("RTData").Points = [
                37, 0, 0.5, 0, 100, 0, 0.5, 0, 277, 0.9, 0.5, 0]
            # VTK_MAXIMUM_INTENSITY_BLEND (1). ParaView 5.11's BlendMode enumeration lists only
            # Composite, Isosurface and Slice, so the value goes in past the domain; "Volume"'s
            # smart mapper draws it, as does "Octree Volume".
            d.GetProperty("BlendMode").SetElement(0, 1)
            d.UpdateVTKObjects()
        d = parity(wavelet, ("POINTS", "RTData"), configure, 2.0)  # measured 0.82
        # And it is a projection, not the composite picture.
        mip = ovtest.read_png(os.path.join(out, "max_intensity_Octree_Volume.png"))
        d.SetRepresentationType("Octree Volume")
        d.GetProperty("BlendMode").SetElement(0, 0)
        d.UpdateVTKObjects()
        path = os.path.join(out, "max_intensity_composite.png")
        SaveScreenshot(path, GetActiveView())
        e = ovtest.rmse(mip, ovtest.read_png(path))
        print("max_intensity: projection vs composite RMSE %.2f" % e)
        check(e > 5, "the maximum intensity projection looks like the composite image")
    elif case in ("transfer2d_gradient", "transfer2d_array"):
        arrays = ProgrammableFilter(Input=wavelet)
        arrays.Script = ARRAYS_SCRIPT
        arrays.CopyArrays = 0
        arrays.UpdatePipeline()
        lo, hi = arrays.PointData["RTData"].GetRange()
        by_gradient = case == "transfer2d_gradient"

        def configure(d):
            GetColorTransferFunction("RTData")
            # The y axis first: in the GUI, a change of ColorArray2Name gives the display another
            # (fresh) 2-D function proxy, as choosing the second array in the panel does.
            d.UseTransfer2D = 1
            d.UseGradientForTransfer2D = 1 if by_gradient else 0
            if not by_gradient:
                d.ColorArray2Name = ["POINTS", "other"]
            tf2d = d.TransferFunction2D or GetTransferFunction2D("RTData")
            if by_gradient:
                # The table spans the scalar range x [0, 1/4 of it] (VTK's GPU mapper's axes).
                ymax = 0.25 * (hi - lo)
                tf2d.Range = [lo, hi, 0.0, ymax]
                # (x, y, width, height, r, g, b, a): steep flanks of the upper values in orange,
                # the flat cores faintly in blue.
                tf2d.Boxes = [140, 0.15 * ymax, hi - 140, 0.85 * ymax, 1.0, 0.55, 0.1, 0.05,
                              200, 0.0, hi - 200, 0.15 * ymax, 0.2, 0.4, 1.0, 0.02]
            else:
                ylo, yhi = arrays.PointData["other"].GetRange()
                tf2d.Range = [lo, hi, ylo, yhi]
                mid = 0.5 * (ylo + yhi)
                tf2d.Boxes = [130, mid, hi - 130, yhi - mid, 1.0, 0.5, 0.2, 0.2,
                              130, ylo, hi - 130, mid - ylo, 0.2, 0.6, 1.0, 0.04]
            tf2d.OutputDimensions = [64, 64]
            d.TransferFunction2D = tf2d
        parity(arrays, ("POINTS", "RTData"), configure, MAX_RMSE_2D[case])
        # The 2-D function is what is drawn: the 1-D functions give another picture.
        shot2d = ovtest.read_png(os.path.join(out, "%s_Octree_Volume.png" % case))
        d = GetDisplayProperties(arrays, GetActiveView())
        d.SetRepresentationType("Octree Volume")
        GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 277, 0.3, 0.5, 0]
        d.UseTransfer2D = 0
        path = os.path.join(out, "%s_1d.png" % case)
        SaveScreenshot(path, GetActiveView())
        e = ovtest.rmse(shot2d, ovtest.read_png(path))
        print("%s: 2-D vs 1-D function RMSE %.2f" % (case, e))
        check(e > 5, "the 2-D transfer function looks like the 1-D one")
        hits = [w for w in messages.warnings if "2-D" in w or "TF_2D" in w]
        check(not hits, "2-D transfer function warned about: %s" % hits)
    else:
        raise RuntimeError("unknown case " + case)

    check(not messages.errors, "errors logged: %s" % messages.errors)
    ovtest.close_views()
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)

finish()
