"""The one helper of the Python tests (every layer): checks, standard scenes, windows and views,
captures, image comparisons, and the messages VTK logs.

Layers import it with
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest
It imports no ParaView module at load time (pvpython, pvbatch and the GUI all can use it);
the ParaView helpers import paraview.simple when called.

OpenGL errors: VTK's OpenGL state checks log "OpenGL errors detected" (and Mesa, with
MESA_DEBUG=1, "Mesa: User error"); every rendering test's CTest FAIL_REGULAR_EXPRESSION fails on
them (Testing/CMakeLists.txt, octreevolume_add_rendering_test). gl_errors() counts them inside a
script, for tests that assert on them directly.
"""
import math
import os
import shutil
import sys

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter

failures = []


# ------------------------------------------------------------------ checks
def check(condition, message):
    """Records (and prints) a failed check; finish() then fails the test script."""
    if not condition:
        failures.append(message)
        print("FAIL:", message)
        sys.stdout.flush()


def finish(exit=sys.exit):
    """Ends a test script: status 1 if any check failed (exit: sys.exit, or os._exit)."""
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.stdout.flush()
        exit(1)
    print("ok")
    sys.stdout.flush()


class Messages:
    """Every error and warning that reaches VTK's output window (they are still printed)."""

    def __init__(self):
        self.errors, self.warnings = [], []
        ow = vtkOutputWindow.GetInstance()
        ow.AddObserver(vtkCommand.ErrorEvent, self._error)
        ow.AddObserver(vtkCommand.WarningEvent, self._warning)

    def _error(self, obj, event, text=None):
        self.errors.append(text or "")
    _error.CallDataType = "string0"

    def _warning(self, obj, event, text=None):
        self.warnings.append(text or "")
    _warning.CallDataType = "string0"

    def clear(self):
        del self.errors[:]
        del self.warnings[:]

    def gl_errors(self):
        """The logged messages that report OpenGL errors."""
        return [m for m in self.errors + self.warnings
                if "OpenGL errors detected" in m or "OpenGL error" in m]


# ------------------------------------------------------------------ images
def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    d = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(d[1], d[0], -1)[:, :, :3].astype(int)


def visible(arr, background=(25, 25, 38), level=8):
    """Share of the pixels that differ from the background (0-255 values) by more than `level`."""
    return float(np.mean(np.abs(arr.astype(float) - np.array(background)).max(axis=2) > level))


def rmse(a, b):
    return math.sqrt(float(np.mean((a.astype(float) - b.astype(float)) ** 2)))


def compare_arrays(a, b, max_rmse=1.0, max_bad=0.002, label="image"):
    """An error message, or None: RMSE (8-bit units) and the share of pixels off by more than 16."""
    if a.shape != b.shape:
        return "%s: size %s, reference %s" % (label, a.shape, b.shape)
    diff = np.abs(a.astype(float) - b.astype(float))
    e = math.sqrt(float(np.mean(diff ** 2)))
    bad = float(np.mean(diff.max(axis=2) > 16))
    print("%s: RMSE %.3f, pixels off by >16: %.4f%%" % (label, e, 100 * bad))
    if e > max_rmse or bad > max_bad:
        return "%s differs (RMSE %.3f, bad %.4f)" % (label, e, bad)
    return None


def compare_baseline(png, baseline, update=False, max_rmse=1.0, max_bad=0.002):
    """Compares `png` with `baseline`; returns an error message or None. `update` copies."""
    if update:
        shutil.copyfile(png, baseline)
        print("baseline written:", baseline)
        return None
    if not os.path.exists(baseline):
        return "missing baseline " + baseline
    return compare_arrays(read_png(png), read_png(baseline), max_rmse, max_bad,
                          os.path.basename(png))


# ------------------------------------------------------------------ scenes (plain VTK data)
def wavelet(n=48):
    """vtkRTAnalyticSource's wavelet on n^3 points centred on the origin (values about 37-277)."""
    from vtkmodules.vtkImagingCore import vtkRTAnalyticSource
    src = vtkRTAnalyticSource()
    h = n // 2
    src.SetWholeExtent(-h + 1, h, -h + 1, h, -h + 1, h)
    src.Update()
    return src.GetOutput()


def image_from(values, spacing=(1, 1, 1), origin=(0, 0, 0), cells=False, name="values"):
    """vtkImageData whose point (or cell) data is `values` (numpy, indexed [z, y, x, ...])."""
    from vtkmodules.vtkCommonDataModel import vtkImageData
    img = vtkImageData()
    shape = values.shape[:3]
    dims = (shape[2], shape[1], shape[0])
    img.SetDimensions(*[d + 1 for d in dims] if cells else dims)
    img.SetSpacing(*spacing)
    img.SetOrigin(*origin)
    comps = values.shape[3] if values.ndim == 4 else 1
    flat = np.ascontiguousarray(values).reshape(-1, comps) if comps > 1 else \
        np.ascontiguousarray(values).reshape(-1)
    arr = numpy_to_vtk(flat, deep=1)
    arr.SetName(name)
    data = img.GetCellData() if cells else img.GetPointData()
    data.SetScalars(arr)
    return img


def blobs(n=40, seed=3):
    """Five Gaussian blobs in [0, 1] on an n^3 grid (numpy, [z, y, x])."""
    rng = np.random.default_rng(seed)
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    v = np.zeros((n, n, n))
    for _ in range(5):
        c = rng.uniform(0.25 * n, 0.75 * n, 3)
        r = rng.uniform(0.08, 0.16) * n
        v = np.maximum(v, np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / r ** 2))
    return v


def ripple_field(n):
    """A smooth uint8 field on an n^3 grid (numpy, [z, y, x]): ripples inside a ball, zero
    outside; about half of it lies below 150. Built slab by slab (small temporaries at 512^3)."""
    v = np.empty((n, n, n), np.uint8)
    x = np.linspace(-1, 1, n, dtype=np.float32)
    for k in range(n):
        r = np.sqrt(x[None, :] ** 2 + x[:, None] ** 2 + x[k] ** 2)
        f = 0.5 + 0.5 * np.sin(9 * r) * np.cos(5 * x[None, :])
        v[k] = (255 * np.clip(f * (r < 1), 0, 1)).astype(np.uint8)
    return v


def scalar_property(lo, hi, opacity=0.3, threshold=0.35, shade=False):
    """A vtkVolumeProperty: blue-green-orange over [lo, hi], transparent below `threshold` of the
    range, then a ramp to `opacity`."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty
    ctf = vtkColorTransferFunction()
    ctf.AddRGBPoint(lo, 0.1, 0.2, 0.9)
    ctf.AddRGBPoint(lo + 0.5 * (hi - lo), 0.3, 0.9, 0.4)
    ctf.AddRGBPoint(hi, 1.0, 0.3, 0.1)
    otf = vtkPiecewiseFunction()
    otf.AddPoint(lo, 0.0)
    otf.AddPoint(lo + threshold * (hi - lo), 0.0)
    otf.AddPoint(hi, opacity)
    p = vtkVolumeProperty()
    p.SetColor(ctf)
    p.SetScalarOpacity(otf)
    p.SetInterpolationTypeToLinear()
    if shade:
        p.ShadeOn()
        p.SetAmbient(0.2)
        p.SetDiffuse(0.8)
        p.SetSpecular(0.3)
        p.SetSpecularPower(20)
    return p


# ------------------------------------------------------------------ plain VTK windows
VTK_BACKGROUND = (0.1, 0.1, 0.15)


def render_window(width=256, height=None, background=VTK_BACKGROUND):
    """An off-screen vtkRenderWindow without multisampling, and its one renderer."""
    from vtkmodules.vtkRenderingCore import vtkRenderer, vtkRenderWindow
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    ren = vtkRenderer()
    ren.SetBackground(*background)
    rw = vtkRenderWindow()
    rw.SetSize(width, height or width)
    rw.SetMultiSamples(0)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    return ren, rw


def volume_of(data, prop, mapper):
    """A vtkVolume drawing `data` with `mapper` and `prop`."""
    from vtkmodules.vtkRenderingCore import vtkVolume
    mapper.SetInputData(data)
    vol = vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    return vol


def standard_view(ren, azimuth=30, elevation=20, zoom=1.0):
    """Resets the renderer's camera onto its props and turns it."""
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    cam.Zoom(zoom)
    ren.ResetCameraClippingRange()


def capture(rw):
    """Renders `rw` and returns (RGB array [row from the bottom, column, 3] uint8, the
    vtkWindowToImageFilter that read it)."""
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter
    rw.Render()
    w2i = vtkWindowToImageFilter()
    w2i.SetInput(rw)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    img = w2i.GetOutput()
    dims = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(dims[1], dims[0], 3), w2i


def save_png(w2i, path):
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(w2i.GetOutputPort())
    writer.Write()


# ------------------------------------------------------------------ ParaView views
def new_view(size=260):
    """A paraview.simple render view with a fixed background, no FXAA, no orientation axes;
    size: the edge of a square view, or [width, height] (in the GUI, OCTREEVOLUME_IN_GUI set, the
    layout's widget decides)."""
    from paraview.simple import AssignViewToLayout, CreateRenderView
    v = CreateRenderView()
    if os.environ.get("OCTREEVOLUME_IN_GUI"):
        # In the GUI a view renders only once it has a widget: place it in the visible layout
        # (the widget then sets its size).
        AssignViewToLayout(view=v)
    v.ViewSize = list(size) if isinstance(size, (list, tuple)) else [size, size]
    v.OrientationAxesVisibility = 0
    # FXAA (on by default in parallel runs) would smooth the multi-rank images only.
    v.UseFXAA = 0
    v.Background = [0.1, 0.1, 0.15]
    try:
        v.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    return v


def frame(v, azimuth=30, elevation=20):
    """Resets the camera of view v onto its data and turns it."""
    from paraview.simple import GetActiveCamera, SetActiveView
    SetActiveView(v)
    v.ResetCamera()
    cam = GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    v.ResetCamera()


def close_views():
    """Renders, then deletes, every view, one at a time. With several views, ParaView 5.11 (VTK
    9.2) releases each view's volume mappers at exit without making that view's context current
    (vtkRenderWindow::RemoveRenderer), and the GPU mapper behind "Volume" then binds a buffer name
    of its own context in another one: GL_INVALID_OPERATION, logged as "failed at
    glDeleteFramebuffers" (measured with "Volume" alone in two views). Rendering a view makes its
    context current for its deletion."""
    from paraview.simple import Delete, GetViews, Render
    for v in list(GetViews()):
        Render(v)
        Delete(v)
