"""A plain vtkRenderWindow drawing with vtkOctreeVolumeMapper beside a ParaView view, in one
pvpython process, with many datasets (issue 14's sequence).

Usage: pvpython TestMixedWindows.py <plugin.so> <python dir> <out dir>

Six uint8 volumes are written as .vti files. Each is read from its file and shown in the ParaView
view as "Volume" and then as "Octree Volume" (camera set explicitly, LockBounds on), and read
and drawn in the plain window (twice: the second frame comes from the cache); then the ParaView
source is deleted while the plain window's context is current. Checks:
- no OpenGL error is logged (also CTest's FAIL_REGULAR_EXPRESSION on the output);
- no frame is blank, and every "Octree Volume" frame matches the "Volume" frame of the same data;
- the plain window's cached frame equals the frame it repeats, and the first dataset drawn again
  at the end equals its first frame (nothing of the mapper's GL state went stale).
"""
import os
import sys
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402
from ovtest import check, finish  # noqa: E402

DATASETS = 6
SIZE = 200

try:
    from paraview.simple import *  # noqa: F401,F403
    import numpy as np
    plugin, python_dir, out = sys.argv[1:4]
    os.makedirs(out, exist_ok=True)
    sys.path.insert(0, python_dir)
    LoadPlugin(plugin, remote=False, ns=globals())
    from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader, vtkXMLImageDataWriter
    from vtkmodules.vtkRenderingCore import (vtkColorTransferFunction, vtkRenderer,
                                             vtkRenderWindow, vtkVolume, vtkVolumeProperty)
    messages = ovtest.Messages()

    # ---- The data: spheres of growing size and resolution, uint8, one file each.
    files = []
    for i in range(DATASETS):
        n = 24 + 4 * i
        z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32)
        c = (n - 1) / 2
        r = np.sqrt((x - c) ** 2 + (y - c) ** 2 + (z - c) ** 2) / (0.5 * n)
        v = np.clip(255 * (1 - r), 0, 255).astype(np.uint8)
        writer = vtkXMLImageDataWriter()
        # Inline binary: Debian 12's expat security updates (2.5.0-1+deb12u2 and later) break
        # VTK 9.2's reading of appended data, VTK's default ("junk after document element").
        writer.SetDataModeToBinary()
        writer.SetFileName(os.path.join(out, "volume%d.vti" % i))
        writer.SetInputData(ovtest.image_from(v, name="values"))
        writer.Write()
        files.append(writer.GetFileName())

    # ---- The plain VTK window.
    ctf = vtkColorTransferFunction()
    ctf.AddRGBPoint(0, 0.1, 0.2, 0.9)
    ctf.AddRGBPoint(255, 1.0, 0.6, 0.1)
    otf = vtkPiecewiseFunction()
    otf.AddPoint(0, 0.0)
    otf.AddPoint(40, 0.0)
    otf.AddPoint(255, 0.7)
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetInterpolationTypeToLinear()
    ren = vtkRenderer()
    ren.SetBackground(*ovtest.VTK_BACKGROUND)
    rw = vtkRenderWindow()  # on screen (Xvfb), as an application's window
    rw.SetSize(SIZE, SIZE)
    rw.SetMultiSamples(0)
    rw.AddRenderer(ren)
    reader = vtkXMLImageDataReader()
    mapper = vtkOctreeVolumeMapper()
    mapper.SetInputConnection(reader.GetOutputPort())
    vol = vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren.AddVolume(vol)

    def plain(path):
        reader.SetFileName(path)
        reader.Update()
        cam = ren.GetActiveCamera()
        cam.SetFocalPoint(23, 23, 23)
        cam.SetPosition(23 + 90, 23 + 60, 23 + 110)
        cam.SetViewUp(0, 1, 0)
        ren.ResetCameraClippingRange()
        first, _ = ovtest.capture(rw)
        first = first.copy()
        rw.Render()
        rw.Render()  # (the capture's window-to-image filter nudges the projection by an ulp)
        cached = mapper.GetLastFrameWasCached()
        again, _ = ovtest.capture(rw)
        return first, again.copy(), cached

    plain_first = plain(files[0])[0]

    # ---- The ParaView view.
    view = ovtest.new_view(SIZE)
    view.LockBounds = 1
    lut = GetColorTransferFunction("values")
    lut.RGBPoints = [0, 0.1, 0.2, 0.9, 255, 1.0, 0.6, 0.1]
    pwf = GetOpacityTransferFunction("values")
    pwf.Points = [0, 0, 0.5, 0, 40, 0, 0.5, 0, 255, 0.7, 0.5, 0]

    for i, path in enumerate(files):
        source = XMLImageDataReader(FileName=[path])
        shots = {}
        for rep in ("Volume", "Octree Volume"):
            d = Show(source, view)
            d.SetRepresentationType(rep)
            ColorBy(d, ("POINTS", "values"))
            d.LookupTable = lut
            d.ScalarOpacityFunction = pwf
            view.CameraPosition = [23 + 90, 23 + 60, 23 + 110]
            view.CameraFocalPoint = [23, 23, 23]
            view.CameraViewUp = [0, 1, 0]
            Render(view)
            png = os.path.join(out, "dataset%d_%s.png" % (i, rep.replace(" ", "_")))
            SaveScreenshot(png, view)
            shots[rep] = ovtest.read_png(png)
            share = ovtest.visible(shots[rep])
            check(share > 0.03, "dataset %d as %s: blank frame (%.3f visible)" % (i, rep, share))
            # The plain window between ParaView's frames, then ParaView's display goes.
            first, again, cached = plain(path)
            check(ovtest.visible(first) > 0.03, "plain window, dataset %d: blank frame" % i)
            check(cached and np.array_equal(first, again),
                  "plain window, dataset %d: the unchanged frame differs or was cast again" % i)
            Hide(source, view)
        e = ovtest.rmse(shots["Volume"], shots["Octree Volume"])
        print("dataset %d: Octree Volume vs Volume RMSE %.2f" % (i, e))
        # Measured 0.14-0.32 (the GPU mapper's first-order sampling against ours).
        check(e < 3.0, "dataset %d: Octree Volume differs from Volume (RMSE %.2f)" % (i, e))
        Delete(source)
        del source

    final = plain(files[0])[0]
    check(np.array_equal(final, plain_first),
          "the plain window's first dataset renders differently at the end (RMSE %.3f)"
          % ovtest.rmse(final, plain_first))
    check(not messages.gl_errors(), "OpenGL errors logged: %s" % messages.gl_errors())
    check(not messages.errors, "errors logged: %s" % messages.errors)
    ovtest.close_views()
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)

finish()
