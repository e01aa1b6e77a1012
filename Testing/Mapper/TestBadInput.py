"""Bad input through vtkOctreeVolumeMapper in a VTK render window (run by pvpython under Xvfb).

Usage: pvpython TestBadInput.py --case NAME --python-dir DIR [--no-alloc]
       NAME is one of the cases below, or "all" (every case in one process, as the leak check
       runs them; --no-alloc leaves out alloc_failure, which needs RLIMIT_AS).

Every case draws a good frame (a wavelet volume left, an opaque sphere right, in one renderer),
then feeds one kind of bad input and renders several frames, and checks:
- exactly one error message, with the expected text, and no other error or warning;
- each frame returns in bounded time;
- the volume draws nothing (its part of the window is background), while the sphere (or, where
  the bad thing is the renderer itself, a sphere in a second renderer) renders as before;
- after the good input is back, the frame equals the first good frame.
"""
import argparse
import math
import os
import resource
import sys
import time

parser = argparse.ArgumentParser()
parser.add_argument("--case", required=True)
parser.add_argument("--python-dir", required=True)
parser.add_argument("--no-alloc", action="store_true")
args = parser.parse_args()
sys.path.insert(0, args.python_dir)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
from ovtest import Messages, check, finish, rmse  # noqa: E402

import numpy as np  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkStringArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkActor, vtkColorTransferFunction, vtkPolyDataMapper, vtkRenderer, vtkRenderWindow,
    vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401

SIZE = 160
BACKGROUND = (0.1, 0.1, 0.15)
FRAMES = 4            # bad frames rendered per case: still exactly one message
MAX_FRAME_SECONDS = 10.0



# ------------------------------------------------------------------ messages
messages = Messages()


# ------------------------------------------------------------------ scene
def wavelet():
    src = vtkRTAnalyticSource()
    src.SetWholeExtent(-10, 10, -10, 10, -10, 10)
    src.Update()
    img = vtkImageData()
    img.DeepCopy(src.GetOutput())
    return img


def good_property():
    ctf = vtkColorTransferFunction()
    ctf.AddRGBPoint(37, 0.1, 0.2, 0.9)
    ctf.AddRGBPoint(157, 0.3, 0.9, 0.4)
    ctf.AddRGBPoint(277, 1.0, 0.3, 0.1)
    otf = vtkPiecewiseFunction()
    otf.AddPoint(37, 0.0)
    otf.AddPoint(100, 0.0)
    otf.AddPoint(277, 0.6)
    p = vtkVolumeProperty()
    p.SetColor(ctf)
    p.SetScalarOpacity(otf)
    p.SetInterpolationTypeToLinear()
    return p


def sphere_actor(center, radius, color):
    s = vtkSphereSource()
    s.SetCenter(*center)
    s.SetRadius(radius)
    s.SetThetaResolution(24)
    s.SetPhiResolution(24)
    m = vtkPolyDataMapper()
    m.SetInputConnection(s.GetOutputPort())
    a = vtkActor()
    a.SetMapper(m)
    a.GetProperty().SetColor(*color)
    return a, s


def set_camera(cam):
    cam.SetFocalPoint(10, 0, 0)
    cam.SetPosition(10, 0, 90)
    cam.SetViewUp(0, 1, 0)
    cam.SetViewAngle(30)
    cam.SetClippingRange(40, 140)


class Scene:
    def __init__(self):
        self.good = wavelet()
        self.prop = good_property()
        self.ren = vtkRenderer()
        self.ren.SetBackground(*BACKGROUND)
        self.rw = vtkRenderWindow()
        self.rw.SetSize(SIZE, SIZE)
        self.rw.SetMultiSamples(0)
        self.rw.SetOffScreenRendering(1)
        self.rw.AddRenderer(self.ren)
        self.mapper = vtkOctreeVolumeMapper()
        self.mapper.SetInputData(self.good)
        self.volume = vtkVolume()
        self.volume.SetMapper(self.mapper)
        self.volume.SetProperty(self.prop)
        self.ren.AddVolume(self.volume)
        self.sphere, self.sphere_source = sphere_actor((22, 0, 0), 5, (1.0, 0.9, 0.3))
        self.ren.AddActor(self.sphere)
        # A second renderer (top right corner) for the cases that break the first renderer.
        self.ren2 = vtkRenderer()
        self.ren2.SetViewport(0.75, 0.75, 1.0, 1.0)
        self.ren2.SetBackground(*BACKGROUND)
        self.other, _ = sphere_actor((0, 0, 0), 1, (0.3, 1.0, 0.5))
        self.ren2.AddActor(self.other)
        self.rw.AddRenderer(self.ren2)
        set_camera(self.ren.GetActiveCamera())
        self.ren2.ResetCamera()

    def capture(self):
        t = time.time()
        self.rw.Render()
        seconds = time.time() - t
        w2i = vtkWindowToImageFilter()
        w2i.SetInput(self.rw)
        w2i.SetInputBufferTypeToRGB()
        w2i.ReadFrontBufferOff()
        w2i.Update()
        img = w2i.GetOutput()
        d = img.GetDimensions()
        arr = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(d[1], d[0], 3).astype(float)
        return arr, seconds


# Regions of the window (rows, columns), from the camera above: the volume spans x in [-10, 10]
# (columns about 8..79), the sphere x in [17, 27] (about 103..136), the second renderer the top
# right quarter.
VOLUME = (slice(60, 100), slice(20, 65))
SPHERE = (slice(72, 88), slice(110, 130))
OTHER = (slice(125, 155), slice(125, 155))


def visible(patch):
    bg = np.array(BACKGROUND) * 255
    return float(np.mean(np.abs(patch - bg).max(axis=2) > 8))


# ------------------------------------------------------------------ bad inputs
# Each returns (expected text, apply, restore, which regions must still render).

def image_like(good, dims=None, spacing=None, extent=None):
    img = vtkImageData()
    if extent is not None:
        img.SetExtent(*extent)
    else:
        img.SetExtent(good.GetExtent())
    if dims is not None:
        img.SetDimensions(*dims)
    img.SetOrigin(good.GetOrigin())
    img.SetSpacing(*(spacing or good.GetSpacing()))
    return img


def copy_of(good):
    img = vtkImageData()
    img.DeepCopy(good)
    return img


def bad_non_image(s):
    src = vtkSphereSource()

    def apply():
        s.mapper.SetInputConnection(src.GetOutputPort())
    return "the input is a vtkPolyData: vtkOctreeVolumeMapper renders vtkImageData only", apply


def bad_no_scalars(s):
    img = image_like(s.good)

    def apply():
        s.mapper.SetInputData(img)
    return "the input has no scalars to render", apply


def bad_string_array(s):
    img = copy_of(s.good)
    names = vtkStringArray()
    names.SetName("names")
    names.SetNumberOfValues(img.GetNumberOfPoints())
    for i in range(img.GetNumberOfPoints()):
        names.SetValue(i, "abc"[i % 3])
    img.GetPointData().AddArray(names)

    def apply():
        s.mapper.SetInputData(img)
        s.mapper.SetScalarModeToUsePointFieldData()
        s.mapper.SelectScalarArray("names")
    return "point array 'names' is a vtkStringArray of string, not numeric", apply


def bad_components5(s):
    img = image_like(s.good)
    a = numpy_to_vtk(np.ones((img.GetNumberOfPoints(), 5), dtype=np.float32), deep=1)
    a.SetName("five")
    img.GetPointData().SetScalars(a)

    def apply():
        s.mapper.SetInputData(img)
    return "array 'five' has 5 components of type float", apply


def bad_zero_extent(s):
    img = image_like(s.good, extent=(-10, 10, -10, 10, 0, -1))
    a = numpy_to_vtk(np.zeros(0, dtype=np.float32), deep=1)
    a.SetName("values")
    img.GetPointData().SetScalars(a)

    def apply():
        s.mapper.SetInputData(img)
    return "the input image has no points: its extent (-10, 10, -10, 10, 0, -1) is empty along z", \
        apply


def bad_spacing_negative(s):
    img = copy_of(s.good)
    img.SetSpacing(1, -1, 1)

    def apply():
        s.mapper.SetInputData(img)
    return "the input image's spacing (1, -1, 1) is invalid", apply


def bad_spacing_zero(s):
    img = copy_of(s.good)
    img.SetSpacing(1, 1, 0)

    def apply():
        s.mapper.SetInputData(img)
    return "the input image's spacing (1, 1, 0) is invalid", apply


def bad_overflow32(s):
    # 2049 x 2048 x 1024 points are 2^32 + 2^21: a 32-bit product would wrap to the 2^21 tuples
    # the array really has, and the kernel would read far beyond it. Nothing big is allocated.
    img = vtkImageData()
    img.SetDimensions(2049, 2048, 1024)
    img.SetOrigin(-10, -10, -10)
    img.SetSpacing(1e-2, 1e-2, 1e-2)
    a = numpy_to_vtk(np.full(2 ** 21, 200, dtype=np.uint8), deep=1)
    a.SetName("values")
    img.GetPointData().SetScalars(a)

    def apply():
        s.mapper.SetInputData(img)
    return ("array 'values' has 2097152 tuples, but the image's 2049 x 2048 x 1024 points need "
            "4297064448"), apply


def bad_alloc_failure(s):
    # A real 512^3 uint8 volume (zero pages of calloc: reserved, never touched) with the address
    # space limited to what the process has now plus a little: the octree (about 53 MB) cannot
    # be allocated, and std::bad_alloc must come back as one message, not a crash.
    n = 512
    values = np.zeros(n ** 3, dtype=np.uint8)
    img = vtkImageData()
    img.SetDimensions(n, n, n)
    img.SetOrigin(-10, -10, -10)
    img.SetSpacing(20.0 / (n - 1), 20.0 / (n - 1), 20.0 / (n - 1))
    a = numpy_to_vtk(values, deep=0)
    a.SetName("values")
    img.GetPointData().SetScalars(a)
    saved = resource.getrlimit(resource.RLIMIT_AS)
    keep = [values, a]

    def apply():
        s.mapper.SetInputData(img)
        with open("/proc/self/statm") as f:
            vm = int(f.read().split()[0]) * resource.getpagesize()
        resource.setrlimit(resource.RLIMIT_AS, (vm + 8 * 2 ** 20, saved[1]))

    def restore():
        resource.setrlimit(resource.RLIMIT_AS, saved)
        del keep[:]
    return "out of memory: the octree for 511 x 511 x 511 cells could not be allocated", apply, \
        restore


def bad_opacity_no_points(s):
    def apply():
        s.prop.SetScalarOpacity(vtkPiecewiseFunction())
    return "the scalar opacity function has no points", apply


def bad_color_no_points(s):
    def apply():
        s.prop.SetColor(vtkColorTransferFunction())
    return "the colour transfer function has no points", apply


def bad_nan_camera(s):
    def apply():
        s.ren.GetActiveCamera().SetPosition(float("nan"), 0, 90)
    return "the camera is not usable: its view-projection matrix is not finite", apply


def bad_nan_volume_matrix(s):
    # VTK's frustum culler drops a volume with non-finite bounds before its mapper is called
    # (nothing drawn, nothing said); without culling the mapper sees the matrix and says so.
    s.ren.GetCullers().RemoveAllItems()

    def apply():
        s.volume.SetPosition(float("inf"), 0, 0)
    return "the volume's matrix (position, orientation, scale or user matrix) is not finite", apply


def bad_zero_viewport(s):
    def apply():
        s.ren.SetViewport(0.3, 0.3, 0.3, 0.3)
    return "the renderer's viewport is empty (0 x 0 pixels)", apply


CASES = {
    "non_image": bad_non_image,
    "no_scalars": bad_no_scalars,
    "string_array": bad_string_array,
    "components5": bad_components5,
    "zero_extent": bad_zero_extent,
    "spacing_negative": bad_spacing_negative,
    "spacing_zero": bad_spacing_zero,
    "overflow32": bad_overflow32,
    "alloc_failure": bad_alloc_failure,
    "opacity_no_points": bad_opacity_no_points,
    "color_no_points": bad_color_no_points,
    "nan_camera": bad_nan_camera,
    "nan_volume_matrix": bad_nan_volume_matrix,
    "zero_viewport": bad_zero_viewport,
}
# What else must render while the volume cannot: the sphere beside it in the same renderer, or,
# where the renderer itself is broken, the sphere in the second renderer.
OTHER_RENDERER_CASES = ("nan_camera", "zero_viewport")


def run_case(name):
    print("---- case", name)
    s = Scene()
    messages.clear()
    good, _ = s.capture()
    check(not messages.errors and not messages.warnings,
          "%s: the good frame printed %s" % (name, messages.errors + messages.warnings))
    check(visible(good[VOLUME]) > 0.5, "%s: good volume not visible" % name)
    check(visible(good[SPHERE]) > 0.9, "%s: sphere not visible" % name)
    check(visible(good[OTHER]) > 0.2, "%s: second renderer's sphere not visible" % name)

    made = CASES[name](s)
    expected, apply = made[0], made[1]
    restore = made[2] if len(made) > 2 else None
    camera = s.ren.GetActiveCamera()
    messages.clear()
    apply()
    slowest = 0.0
    bad = None
    for _ in range(FRAMES):
        bad, seconds = s.capture()
        slowest = max(slowest, seconds)
    if restore:
        restore()
    errors, warnings = list(messages.errors), list(messages.warnings)
    print("%s: %d error(s), %d warning(s), slowest frame %.3f s" %
          (name, len(errors), len(warnings), slowest))
    check(len(errors) == 1, "%s: %d errors instead of one: %s" % (name, len(errors), errors))
    check(all(expected in e for e in errors),
          "%s: expected %r in %s" % (name, expected, errors))
    check(not warnings, "%s: warnings %s" % (name, warnings))
    check(slowest < MAX_FRAME_SECONDS, "%s: a frame took %.1f s" % (name, slowest))
    if name in OTHER_RENDERER_CASES:
        check(rmse(bad[OTHER], good[OTHER]) < 1.0, "%s: the second renderer changed" % name)
    else:
        check(rmse(bad[SPHERE], good[SPHERE]) < 1.0, "%s: the sphere changed" % name)
    if name != "zero_viewport":  # no renderer covers that part of the window then
        check(visible(bad[VOLUME]) < 0.01, "%s: the volume drew something" % name)

    # Good input again: the first frame comes back.
    s.mapper.SetInputData(s.good)
    s.mapper.SetScalarModeToDefault()
    s.volume.SetProperty(good_property())
    s.ren.SetViewport(0, 0, 1, 1)
    s.volume.SetPosition(0, 0, 0)
    set_camera(camera)
    messages.clear()
    again, _ = s.capture()
    check(not messages.errors and not messages.warnings,
          "%s: the good frame after it printed %s" % (name, messages.errors + messages.warnings))
    err = rmse(again, good)
    print("%s: good input again, RMSE %.3f against the first frame" % (name, err))
    check(err < 0.5, "%s: the volume does not come back (RMSE %.3f)" % (name, err))
    s.rw.Finalize()


if args.case == "all":
    for case in CASES:
        if case == "alloc_failure" and args.no_alloc:
            continue
        run_case(case)
elif args.case in CASES:
    run_case(args.case)
else:
    print("unknown case", args.case)
    sys.exit(2)
finish()
