"""The "Octree Volume" representation in pvpython (builtin session), one case per run.

Usage: pvpython TestRepresentation.py <plugin.so> <case> <baseline dir> <out dir> [--update]
"""
import math
import os
import sys
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
from ovtest import check, finish  # noqa: E402




try:
    from paraview.simple import *  # noqa: F401,F403
    import ovtest

    plugin, case, baselines, out = sys.argv[1:5]
    update = "--update" in sys.argv
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())

    new_view = ovtest.new_view
    frame = ovtest.frame

    def shot(v, name, baseline=True):
        Render(v)
        path = os.path.join(out, name + ".png")
        SaveScreenshot(path, v)
        if baseline:
            err = ovtest.compare_baseline(path, os.path.join(baselines, "pv_" + name + ".png"), update)
            check(err is None, err)
        return ovtest.read_png(path)

    def wavelet_tf():
        lut = GetColorTransferFunction("RTData")
        lut.RescaleTransferFunction(37.0, 277.0)
        otf = GetOpacityTransferFunction("RTData")
        otf.Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.35, 0.5, 0]
        return lut, otf

    if case == "modes":
        v = new_view()
        d = Show(Wavelet(), v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("POINTS", "RTData"))
        wavelet_tf()
        frame(v)
        check(d.CompositingMode == "Front To Back", "default mode")
        check(abs(d.SampleDistance - 1.0) < 1e-12 and abs(d.EarlyTerminationOpacity - 0.998039) < 1e-12,
              "defaults of SampleDistance / EarlyTerminationOpacity")
        for mode in ("Front To Back", "Back To Front", "First Hit"):
            d.CompositingMode = mode
            if mode == "First Hit":
                d.FirstHitOpacityThreshold = 0.1
            arr = shot(v, "mode_" + mode.replace(" ", "_").lower())
            check(ovtest.visible(arr) > 0.2, mode + ": volume not visible")

    elif case == "switching":
        # From Outline on fresh data, as the GUI's combo box does: the volume shows at once.
        v = new_view()
        d = Show(Wavelet(), v)
        d.SetRepresentationType("Outline")
        Render(v)
        d.SetRepresentationType("Octree Volume")
        frame(v)
        arr = shot(v, "fallback")
        check(ovtest.visible(arr) > 0.2, "switching from Outline shows nothing")
        # "Volume" -> "Octree Volume" keeps the user's transfer function (shared properties).
        v2 = new_view()
        d2 = Show(Wavelet(), v2)
        d2.SetRepresentationType("Volume")
        ColorBy(d2, ("POINTS", "RTData"))
        lut, otf = wavelet_tf()
        d2.ScalarOpacityUnitDistance = 2.5
        frame(v2)
        Render(v2)
        d2.SetRepresentationType("Octree Volume")
        check(d2.LookupTable == lut and d2.ScalarOpacityFunction == otf,
              "transfer functions lost when switching")
        check(abs(d2.ScalarOpacityUnitDistance - 2.5) < 1e-12, "unit distance lost")
        arr = shot(v2, "switched_from_volume")
        check(ovtest.visible(arr) > 0.2, "switched volume not visible")
        # Same picture as "Volume" draws (ParaView's own mapper on Mesa), within measured bounds.
        d2.SetRepresentationType("Volume")
        ref = shot(v2, "reference_volume", baseline=False)
        e = ovtest.rmse(arr, ref)
        print("RMSE Octree Volume vs Volume: %.2f" % e)
        check(e < 3.0, "Octree Volume and Volume differ by RMSE %.2f" % e)

    elif case == "packed":
        # Bake the classification with Pack Voxel Colors, render the packed voxels with Map
        # Scalars off: the same picture as the scalar cell data.
        v = new_view()
        cells = PointDatatoCellData(Input=Wavelet())
        d = Show(cells, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("CELLS", "RTData"))
        lut, otf = wavelet_tf()
        frame(v)
        scalar = shot(v, "packed_reference", baseline=False)
        Hide(cells, v)
        packed = PackVoxelColors(Input=cells, ColorMap=lut, OpacityFunction=otf)
        packed.Scalars = ["CELLS", "RTData"]
        pd = Show(packed, v)
        pd.SetRepresentationType("Octree Volume")
        ColorBy(pd, ("CELLS", "PackedRGBA"))
        pd.MapScalars = 0
        pd.ScalarOpacityUnitDistance = d.ScalarOpacityUnitDistance
        arr = shot(v, "packed_rgba")
        e = ovtest.rmse(arr, scalar)
        print("RMSE packed vs scalar: %.2f" % e)
        check(ovtest.visible(arr) > 0.2 and e < 1.5, "packed voxels render differently (RMSE %.2f)" % e)
        # The same colours as four unsigned char components (VTK's direct RGBA convention).
        Hide(packed, v)
        split = ProgrammableFilter(Input=packed)
        split.Script = (
            "import numpy as np\n"
            "from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy\n"
            "words = vtk_to_numpy(inputs[0].VTKObject.GetCellData().GetArray('PackedRGBA'))\n"
            "rgba = np.ascontiguousarray(words.astype(np.uint32)).view(np.uint8).reshape(-1, 4)\n"
            "a = numpy_to_vtk(rgba.copy(), deep=1)\n"
            "a.SetName('RGBA')\n"
            "output.VTKObject.GetCellData().AddArray(a)\n")
        sd = Show(split, v)
        sd.SetRepresentationType("Octree Volume")
        ColorBy(sd, ("CELLS", "RGBA"))
        sd.MapScalars = 0
        sd.ScalarOpacityUnitDistance = d.ScalarOpacityUnitDistance
        uchar = shot(v, "uchar_rgba", baseline=False)
        check(ovtest.rmse(uchar, arr) == 0.0,
              "4 x uchar RGBA renders differently from packed RGBA (RMSE %.3f)" % ovtest.rmse(uchar, arr))

    elif case == "bad_state":
        # Nonsense values from a script or a state file are clamped; nothing hangs or crashes.
        src = Wavelet()
        src.WholeExtent = [-8, 8, -8, 8, -8, 8]
        v = new_view(160)
        d = Show(src, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("POINTS", "RTData"))
        wavelet_tf()
        frame(v)
        ref = shot(v, "bad_reference", baseline=False)
        for value in (0.0, -5.0, float("nan"), 1e30):
            d.SampleDistance = value
            arr = shot(v, "bad_%s" % str(value).replace(".", "_"), baseline=False)
            check(ovtest.visible(arr) > 0.2, "SampleDistance %r: nothing drawn" % value)
        for prop, value in (("EarlyTerminationOpacity", float("nan")), ("EarlyTerminationOpacity", -3.0),
                            ("FirstHitOpacityThreshold", 7.0), ("NumberOfThreads", -4)):
            setattr(d, prop, value)
            arr = shot(v, "bad_%s" % prop, baseline=False)
            check(ovtest.visible(arr) > 0.2, "%s = %r: nothing drawn" % (prop, value))
        # The same through a saved state file.
        d.SampleDistance = -1.0
        d.EarlyTerminationOpacity = 0.99
        state = os.path.join(out, "bad.pvsm")
        SaveState(state)
        ResetSession()
        LoadPlugin(plugin, remote=False, ns=globals())
        LoadState(state)
        v = GetActiveViewOrCreate("RenderView")
        v.ViewSize = [160, 160]
        Render(v)
        path = os.path.join(out, "bad_state_file.png")
        SaveScreenshot(path, v)
        check(ovtest.visible(ovtest.read_png(path)) > 0.2, "state file with SampleDistance -1")

    elif case == "unsupported":
        # Settings of "Volume" that "Octree Volume" does not draw are warned about, once each,
        # never silently ignored; the volume still draws (composited).
        messages = ovtest.Messages()
        v = new_view(160)
        d = Show(Wavelet(), v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("POINTS", "RTData"))
        wavelet_tf()
        frame(v)
        ref = shot(v, "unsupported_reference", baseline=False)
        check(not messages.warnings, "defaults warned: %s" % messages.warnings)
        settings = (("BlendMode", "Isosurface", "BlendMode"),
                    ("VolumeRenderingMode", "Ray Cast Only", "VolumeRenderingMode"),
                    ("GlobalIlluminationReach", 0.5, "GlobalIlluminationReach"),
                    ("VolumetricScatteringBlending", 0.5, "VolumetricScatteringBlending"),
                    ("VolumeAnisotropy", 0.3, "ScatteringAnisotropy"))
        for prop, value, text in settings:
            del messages.warnings[:]
            setattr(d, prop, value)
            arr = shot(v, "unsupported_%s" % prop, baseline=False)
            shot(v, "unsupported_%s_again" % prop, baseline=False)
            hits = [w for w in messages.warnings if text in w]
            print("%s = %r: %s" % (prop, value, hits))
            check(len(hits) == 1, "%s: %d warnings naming it, expected one" % (prop, len(hits)))
            check(ovtest.visible(arr) > 0.2, "%s: the volume is gone" % prop)
        check(ovtest.rmse(arr, ref) < 0.5, "the ignored settings changed the picture")

    elif case == "empty":
        # An empty image and an image without arrays render nothing, silently.
        v = new_view(120)
        e = ProgrammableSource(OutputDataSetType="vtkImageData", Script="")
        de = Show(e, v)
        de.SetRepresentationType("Octree Volume")
        Render(v)
        p = PassArrays(Input=Wavelet())
        p.PointDataArrays = []
        dp = Show(p, v)
        dp.SetRepresentationType("Octree Volume")
        Render(v)
        print("rendered empty inputs")
    else:
        raise RuntimeError("unknown case " + case)
    ovtest.close_views()
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)

finish(os._exit)
