"""Multiblock input through the "Octree Volume" representation (pvpython, builtin session): a
wavelet cut into 2 x 2 x 1 blocks sharing their faces' point layers, written as a .vtm with
inline binary data, read with ParaView's reader and drawn as "Octree Volume" and as "Volume"
(which uses vtkMultiBlockVolumeMapper for it); also against "Octree Volume" of the uncut volume
(.vti), which the blocks must render like.

Usage: pvpython TestMultiblock.py <plugin.so> <out dir>
"""
import os
import sys
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402
from ovtest import check, finish  # noqa: E402

# Octree Volume vs Volume on the blocks: the GPU mapper's first-order sampling, as for one image
# (TestParity: 0.8-1.0 for one image); measured 0.35 here.
MAX_RMSE_VS_VOLUME = 1.0
# Blocks vs the uncut volume, both "Octree Volume": the mapper test's bound for the split.
MAX_RMSE_VS_WHOLE, MAX_DIFF_VS_WHOLE = 0.25, 4


def write_files(out):
    """The wavelet as one .vti and as a .vtm of 2 x 2 x 1 blocks, inline binary data (Debian's
    expat breaks VTK 9.2's reader of appended data)."""
    from vtkmodules.vtkCommonDataModel import vtkImageData, vtkMultiBlockDataSet
    from vtkmodules.vtkImagingCore import vtkExtractVOI, vtkRTAnalyticSource
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter, vtkXMLMultiBlockDataWriter
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-20, 20, -20, 20, -20, 20)
    src.Update()
    whole = src.GetOutput()
    mb = vtkMultiBlockDataSet()
    for b, (y0, y1, x0, x1) in enumerate(((-20, 0, -20, 0), (-20, 0, 0, 20), (0, 20, -20, 0),
                                          (0, 20, 0, 20))):
        voi = vtkExtractVOI()
        voi.SetInputData(whole)
        voi.SetVOI(x0, x1, y0, y1, -20, 20)
        voi.Update()
        block = vtkImageData()
        block.DeepCopy(voi.GetOutput())
        mb.SetBlock(b, block)
    vti, vtm = os.path.join(out, "wavelet.vti"), os.path.join(out, "wavelet_blocks.vtm")
    w = vtkXMLImageDataWriter()
    w.SetFileName(vti)
    w.SetInputData(whole)
    w.SetDataModeToBinary()
    w.Write()
    w = vtkXMLMultiBlockDataWriter()
    w.SetFileName(vtm)
    w.SetInputData(mb)
    w.SetDataModeToBinary()
    w.Write()
    return vti, vtm


try:
    from paraview.simple import *  # noqa: F401,F403
    plugin, out = sys.argv[1:3]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())
    messages = ovtest.Messages()
    vti, vtm = write_files(out)
    for piece in os.listdir(os.path.join(out, "wavelet_blocks")):
        with open(os.path.join(out, "wavelet_blocks", piece), "rb") as f:
            check(b'format="appended"' not in f.read(), "block %s written appended" % piece)

    blocks = XMLMultiBlockDataReader(FileName=[vtm])
    blocks.UpdatePipeline()
    info = blocks.GetDataInformation()
    print("blocks: %s, %d points, bounds %s" % (info.GetDataSetTypeAsString(),
                                                info.GetNumberOfPoints(), info.GetBounds()))
    whole = XMLImageDataReader(FileName=[vti])

    def configure(d):
        lut = GetColorTransferFunction("RTData")
        lut.RescaleTransferFunction(37.0, 277.0)
        d.ScalarOpacityFunction = CreatePiecewiseFunction(
            Points=[37, 0, 0.5, 0, 120, 0, 0.5, 0, 277, 0.4, 0.5, 0])

    v = ovtest.new_view(260)
    shots = {}
    for source, label in ((blocks, "blocks"), (whole, "whole")):
        d = Show(source, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, ("POINTS", "RTData"))
        configure(d)
        if label == "blocks":
            ovtest.frame(v)
        reps = ("Octree Volume", "Volume") if label == "blocks" else ("Octree Volume",)
        for rep in reps:
            d.SetRepresentationType(rep)
            Render(v)
            path = os.path.join(out, "%s_%s.png" % (label, rep.replace(" ", "_")))
            SaveScreenshot(path, v)
            shots[label, rep] = ovtest.read_png(path)
            share = ovtest.visible(shots[label, rep])
            print("%s as %s: %.1f %% of the view shows the volume" % (label, rep, 100 * share))
            check(share > 0.1, "%s as %s: nothing visible" % (label, rep))
        Hide(source, v)

    e = ovtest.rmse(shots["blocks", "Octree Volume"], shots["blocks", "Volume"])
    print("blocks: Octree Volume vs Volume RMSE %.2f (bound %.1f)" % (e, MAX_RMSE_VS_VOLUME))
    check(e < MAX_RMSE_VS_VOLUME, "blocks: Octree Volume differs from Volume (RMSE %.2f)" % e)
    a, b = shots["blocks", "Octree Volume"], shots["whole", "Octree Volume"]
    e = ovtest.rmse(a, b)
    d = int(abs(a - b).max())
    print("blocks vs uncut volume (Octree Volume): RMSE %.3f, max %d (bounds %.2f, %d)"
          % (e, d, MAX_RMSE_VS_WHOLE, MAX_DIFF_VS_WHOLE))
    check(e <= MAX_RMSE_VS_WHOLE and d <= MAX_DIFF_VS_WHOLE,
          "blocks render unlike the uncut volume (RMSE %.3f, max %d)" % (e, d))
    # Switched to "Octree Volume" without a colour array chosen: the first leaf's point scalars
    # with the fallback ramp, at once (as for one image).
    v2 = ovtest.new_view(200)
    d2 = Show(blocks, v2)
    d2.SetRepresentationType("Octree Volume")
    ovtest.frame(v2)
    Render(v2)
    path = os.path.join(out, "blocks_fallback.png")
    SaveScreenshot(path, v2)
    share = ovtest.visible(ovtest.read_png(path))
    print("blocks without a colour array: %.1f %% visible" % (100 * share))
    check(share > 0.1, "blocks without a colour array: nothing visible")
    check(not messages.errors, "errors logged: %s" % messages.errors)
    ovtest.close_views()
except Exception:
    traceback.print_exc()
    check(False, "exception")
finish()
