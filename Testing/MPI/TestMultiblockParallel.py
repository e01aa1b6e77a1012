"""A .vtm of image blocks (more blocks than ranks) as "Octree Volume" under pvbatch.

Usage: mpirun -np N pvbatch TestMultiblockParallel.py <plugin.so> <out dir> <tag>
Writes <out>/<tag>_<mode>.png; TestMultiblockParallelCompare.py compares the rank counts. The
.vtm (6 blocks of a wavelet cut 3 x 2 x 1, neighbours sharing their faces' points, inline binary
data) is written by the first run into <out>. ParaView's reader hands each rank whole blocks, so
a rank's blocks need not form a box: the exact compositing (on by default) sorts every pixel's
contributions of all ranks' blocks by depth.
Any failure exits non-zero at once (an uncaught exception would hang the MPI job).
"""
import json
import os
import sys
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

    vtm = os.path.join(out, "blocks.vtm")
    if not os.path.exists(vtm):
        # The script runs on the first rank only (pvbatch without --symmetric): plain VTK here.
        from vtkmodules.vtkCommonDataModel import vtkImageData, vtkMultiBlockDataSet
        from vtkmodules.vtkImagingCore import vtkExtractVOI, vtkRTAnalyticSource
        from vtkmodules.vtkIOXML import vtkXMLMultiBlockDataWriter
        src = vtkRTAnalyticSource()
        src.SetWholeExtent(-24, 24, -20, 20, -16, 16)
        src.Update()
        mb = vtkMultiBlockDataSet()
        b = 0
        for y0, y1 in ((-20, 0), (0, 20)):
            for x0, x1 in ((-24, -8), (-8, 8), (8, 24)):
                voi = vtkExtractVOI()
                voi.SetInputData(src.GetOutput())
                voi.SetVOI(x0, x1, y0, y1, -16, 16)
                voi.Update()
                block = vtkImageData()
                block.DeepCopy(voi.GetOutput())
                mb.SetBlock(b, block)
                b += 1
        w = vtkXMLMultiBlockDataWriter()
        w.SetFileName(vtm)
        w.SetInputData(mb)
        w.SetDataModeToBinary()
        w.Write()

    reader = XMLMultiBlockDataReader(FileName=[vtm])
    v = ovtest.new_view([200, 150])
    v.UseFXAA = 1  # ParaView's default
    d = Show(reader, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
    d.ScalarOpacityFunction = CreatePiecewiseFunction(
        Points=[37, 0, 0.5, 0, 120, 0, 0.5, 0, 277, 0.4, 0.5, 0])
    v.ResetCamera()
    cam = v.GetActiveCamera()
    cam.Azimuth(35)
    cam.Elevation(25)
    v.ResetCamera()
    rep = d.GetClientSideObject().GetActiveRepresentation()
    frames = {}
    for mode in ("Front To Back", "Back To Front", "First Hit"):
        d.CompositingMode = mode
        Render(v)
        path = os.path.join(out, "%s_%s.png" % (tag, mode.replace(" ", "_")))
        SaveScreenshot(path, v)
        # The first rank's leaves (fewer than 6 when the blocks are spread), and whether the
        # frame was composited exactly.
        frames[mode] = {"leaves": rep.GetActor().GetMapper().GetLastNumberOfLeaves(),
                        "exact": bool(rep.GetCompositor().GetLastFrameExact())}
        print("%s %s: %.1f %% visible, %s" % (tag, mode, 100 * ovtest.visible(
            ovtest.read_png(path)), frames[mode]))
    with open(os.path.join(out, tag + "_frames.json"), "w") as f:
        json.dump(frames, f)
    sys.stdout.flush()
except Exception:
    traceback.print_exc()
    sys.stdout.flush()
    os._exit(1)
