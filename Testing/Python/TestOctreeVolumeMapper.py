"""vtkOctreeVolumeMapper in real VTK render windows (run by pvpython under Xvfb).

Usage: pvpython TestOctreeVolumeMapper.py --case NAME --python-dir DIR --baselines DIR --out DIR
       [--update-baselines]

Each case renders a scene, saves <out>/<case>.png and compares it with <baselines>/<case>.png
(or checks an invariant that needs no baseline). --update-baselines writes the baselines instead
(look at every one before committing it).
"""
import argparse
import math
import os
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--case", required=True)
parser.add_argument("--python-dir", required=True)
parser.add_argument("--baselines", required=True)
parser.add_argument("--out", required=True)
parser.add_argument("--update-baselines", action="store_true")
args = parser.parse_args()
sys.path.insert(0, args.python_dir)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import numpy as np  # noqa: E402
from ovimages import check, finish, read_png  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import VTK_FLOAT, vtkCommand  # noqa: E402,F401
from vtkmodules.vtkCommonDataModel import (  # noqa: E402
    vtkImageData, vtkPiecewiseFunction, vtkPlane, vtkPlaneCollection)
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkImagingCore import vtkRTAnalyticSource  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader, vtkPNGWriter  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkActor, vtkColorTransferFunction, vtkPolyDataMapper, vtkRenderer, vtkRenderWindow,
    vtkVolume, vtkVolumeProperty, vtkWindowToImageFilter)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper  # noqa: E402
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper  # noqa: E402

SIZE = 256



# ------------------------------------------------------------------ scenes
def wavelet(n=48):
    src = vtkRTAnalyticSource()
    h = n // 2
    src.SetWholeExtent(-h + 1, h, -h + 1, h, -h + 1, h)
    src.Update()
    return src.GetOutput()


def image_from(values, spacing=(1, 1, 1), origin=(0, 0, 0), cells=False, name="values"):
    """vtkImageData whose point (or cell) data is `values` (numpy, indexed [z, y, x, ...])."""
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
    rng = np.random.default_rng(seed)
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64)
    v = np.zeros((n, n, n))
    for _ in range(5):
        c = rng.uniform(0.25 * n, 0.75 * n, 3)
        r = rng.uniform(0.08, 0.16) * n
        v = np.maximum(v, np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / r ** 2))
    return v


def scalar_property(lo, hi, opacity=0.3, threshold=0.35, shade=False):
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


def make_window(mapper_or_volumes, prop=None, data=None, background=(0.1, 0.1, 0.15)):
    ren = vtkRenderer()
    ren.SetBackground(*background)
    rw = vtkRenderWindow()
    rw.SetSize(SIZE, SIZE)
    rw.SetMultiSamples(0)
    rw.SetOffScreenRendering(1)
    rw.AddRenderer(ren)
    return ren, rw


def volume_for(data, prop, mapper=None):
    mapper = mapper or vtkOctreeVolumeMapper()
    mapper.SetInputData(data)
    vol = vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    return vol, mapper


def capture(rw):
    rw.Render()
    w2i = vtkWindowToImageFilter()
    w2i.SetInput(rw)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    img = w2i.GetOutput()
    dims = img.GetDimensions()
    arr = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(dims[1], dims[0], 3)
    return arr, w2i


def save_png(w2i, path):
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(w2i.GetOutputPort())
    writer.Write()


def compare_baseline(name, arr, w2i, max_rmse=1.0, max_bad_fraction=0.002):
    """Against the stored baseline: RMSE (8-bit units) and the share of pixels off by > 16."""
    os.makedirs(args.out, exist_ok=True)
    out = os.path.join(args.out, name + ".png")
    save_png(w2i, out)
    base = os.path.join(args.baselines, name + ".png")
    if args.update_baselines:
        save_png(w2i, base)
        print("baseline written:", base)
        return
    if not os.path.exists(base):
        check(False, "missing baseline " + base)
        return
    ref = read_png(base).astype(np.float64)
    diff = np.abs(arr.astype(np.float64) - ref)
    rmse = math.sqrt(float(np.mean(diff ** 2)))
    bad = float(np.mean(diff.max(axis=2) > 16))
    print("%s: RMSE %.3f, pixels off by >16: %.4f%%" % (name, rmse, 100 * bad))
    check(rmse <= max_rmse and bad <= max_bad_fraction,
          "%s differs from its baseline (RMSE %.3f, bad %.4f)" % (name, rmse, bad))


def visible(arr, background=(0.1, 0.1, 0.15)):
    bg = np.array(background) * 255
    return float(np.mean(np.abs(arr.astype(np.float64) - bg).max(axis=2) > 8))


def standard_view(ren, azimuth=30, elevation=20, zoom=1.0):
    ren.ResetCamera()
    cam = ren.GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    cam.Zoom(zoom)
    ren.ResetCameraClippingRange()


def render_case(data, prop, configure=None, view=None, extra=None):
    ren, rw = make_window(None)
    vol, mapper = volume_for(data, prop)
    if configure:
        configure(mapper)
    ren.AddVolume(vol)
    if extra:
        extra(ren)
    (view or standard_view)(ren)
    arr, w2i = capture(rw)
    return arr, w2i, mapper, ren, rw, vol


# ------------------------------------------------------------------ cases
def case_modes():
    data = wavelet()
    for mode, name in ((0, "front_to_back"), (1, "back_to_front"), (2, "first_hit")):
        prop = scalar_property(37, 277, opacity=0.25)

        def conf(m, mode=mode):
            m.SetCompositingMode(mode)
            m.SetFirstHitOpacityThreshold(0.1)
        arr, w2i, m, *_ = render_case(data, prop, conf)
        check(visible(arr) > 0.2, name + ": volume not visible")
        compare_baseline("mode_" + name, arr, w2i)


def case_input_kinds():
    n = 32
    v = blobs(n)
    # uint8 point scalars, uint16 cell scalars, int (VTK_INT) point scalars.
    for dtype, cells, tag in ((np.uint8, False, "uint8_point"), (np.uint16, True, "uint16_cell"),
                              (np.int32, False, "int32_point"), (np.float64, True, "float64_cell"),
                              (np.uint32, False, "uint32_point_mapped")):
        hi = 250.0 if dtype == np.uint8 else 4000.0
        data = image_from((v * hi).astype(dtype), cells=cells)
        arr, w2i, m, *_ = render_case(data, scalar_property(0, hi, 0.5))
        check(visible(arr) > 0.05, tag + ": nothing visible")
        compare_baseline("input_" + tag, arr, w2i)
    # Colours carried by the voxels: 4 x uchar, packed uint32, packed int64 with auxiliary bits.
    rgba = np.zeros((n, n, n, 4), np.uint8)
    on = v > 0.4
    rgba[..., 0] = (255 * v).astype(np.uint8)
    rgba[..., 1] = np.linspace(30, 220, n, dtype=np.uint8)[None, None, :]
    rgba[..., 2] = 90
    rgba[..., 3] = np.where(v > 0.75, 255, (120 * v).astype(np.uint8))
    rgba[~on] = 0
    direct = vtkVolumeProperty()
    direct.IndependentComponentsOff()
    direct.SetScalarOpacityUnitDistance(1.0)
    packed32 = rgba.view(np.uint32)[..., 0]
    packed64 = packed32.astype(np.int64) | (np.int64(0x1234) << 32)
    images = {}
    for arr_in, tag in ((rgba, "rgba8_cell"), (packed32, "packed32_cell"), (packed64, "packed64_cell")):
        data = image_from(arr_in, cells=True)
        arr, w2i, m, *_ = render_case(data, direct)
        check(visible(arr) > 0.05, tag + ": nothing visible")
        images[tag] = arr
        compare_baseline("input_" + tag, arr, w2i)
    check(np.array_equal(images["rgba8_cell"], images["packed32_cell"]),
          "4 x uchar and packed uint32 must render identically")
    check(np.array_equal(images["packed32_cell"], images["packed64_cell"]),
          "64-bit voxels must render like their low 32 bits")


def case_sphere_inside():
    data = wavelet()
    prop = scalar_property(37, 277, opacity=0.08, threshold=0.2)

    def extra(ren):
        s = vtkSphereSource()
        s.SetRadius(9)
        s.SetThetaResolution(32)
        s.SetPhiResolution(32)
        pm = vtkPolyDataMapper()
        pm.SetInputConnection(s.GetOutputPort())
        a = vtkActor()
        a.SetMapper(pm)
        a.GetProperty().SetColor(1, 1, 1)
        ren.AddActor(a)
    arr, w2i, *_ = render_case(data, prop, extra=extra)
    compare_baseline("sphere_inside", arr, w2i)
    # The sphere shows through the volume (it differs from the volume alone), and the volume in
    # front of it tints it (it differs from the sphere alone).
    volume_only, *_ = render_case(data, prop)
    no_volume = scalar_property(37, 277, opacity=0.0, threshold=0.2)
    sphere_only, *_ = render_case(data, no_volume, extra=extra)
    centre = (slice(SIZE // 2 - 4, SIZE // 2 + 4), slice(SIZE // 2 - 4, SIZE // 2 + 4))
    d_volume = float(np.abs(arr[centre].astype(float) - volume_only[centre]).mean())
    d_sphere = float(np.abs(arr[centre].astype(float) - sphere_only[centre]).mean())
    print("sphere inside: %.1f from the volume alone, %.1f from the sphere alone" % (d_volume, d_sphere))
    check(d_volume > 20, "the sphere does not show through the volume")
    check(d_sphere > 2, "the volume in front of the sphere has no effect")


def case_cropping_and_clipping():
    data = wavelet()
    prop = scalar_property(37, 277, opacity=0.4, threshold=0.25)

    def crop(m):
        m.CroppingOn()
        m.SetCroppingRegionPlanes(-23, 10, -23, 23, -10, 23)
        m.SetCroppingRegionFlagsToSubVolume()
    arr, w2i, *_ = render_case(data, prop, crop)
    compare_baseline("cropping_subvolume", arr, w2i)

    def cross(m):
        m.CroppingOn()
        m.SetCroppingRegionPlanes(-10, 10, -10, 10, -10, 10)
        m.SetCroppingRegionFlagsToInvertedCross()
    arr, w2i, *_ = render_case(data, prop, cross)
    compare_baseline("cropping_inverted_cross", arr, w2i)

    def clip(m):
        p = vtkPlane()
        p.SetOrigin(0, 0, 0)
        p.SetNormal(1, 0.4, 0.2)
        planes = vtkPlaneCollection()
        planes.AddItem(p)
        m.SetClippingPlanes(planes)
    arr, w2i, *_ = render_case(data, prop, clip)
    compare_baseline("clipping_plane", arr, w2i)


def case_views():
    data = wavelet()
    prop = scalar_property(37, 277, opacity=0.3)

    def parallel(ren):
        standard_view(ren, 60, 30)
        ren.GetActiveCamera().ParallelProjectionOn()
        ren.ResetCamera()
    arr, w2i, *_ = render_case(data, prop, view=parallel)
    compare_baseline("parallel_projection", arr, w2i)

    def inside(ren):
        cam = ren.GetActiveCamera()
        cam.SetPosition(2, 3, 5)
        cam.SetFocalPoint(0, 0, -20)
        cam.SetViewUp(0, 1, 0)
        cam.SetViewAngle(60)
        cam.SetClippingRange(0.5, 200)
    arr, w2i, *_ = render_case(data, scalar_property(37, 277, opacity=0.05, threshold=0.3), view=inside)
    check(visible(arr) > 0.9, "a camera inside the volume sees it everywhere")
    compare_baseline("camera_inside", arr, w2i)

    # An explicit projection matrix (as IceT installs) is used as given: the camera's own
    # projection, made explicit, gives the same picture; a shifted one moves the volume.
    normal, *_ = render_case(data, prop)

    def explicit(ren, shift=0.0):
        standard_view(ren)
        cam = ren.GetActiveCamera()
        from vtkmodules.vtkCommonMath import vtkMatrix4x4
        m = vtkMatrix4x4()
        m.DeepCopy(cam.GetProjectionTransformMatrix(1.0, -1, 1))
        m.SetElement(0, 2, m.GetElement(0, 2) + shift)
        cam.SetExplicitProjectionTransformMatrix(m)
        cam.UseExplicitProjectionTransformMatrixOn()
    same, *_ = render_case(data, prop, view=explicit)
    check(rmse(same, normal) < 0.01, "explicit projection differs (RMSE %.3f)" % rmse(same, normal))
    # An off-centre window (as tiles and IceT produce) moves the volume by the expected pixels.
    moved, *_ = render_case(data, prop, view=lambda ren: (standard_view(ren),
                                                         ren.GetActiveCamera().SetWindowCenter(0.5, 0)))
    dx = int(round(0.5 * SIZE / 2))
    shifted = np.roll(normal, -dx, axis=1)
    check(rmse(moved[:, :SIZE - dx], shifted[:, :SIZE - dx]) < 1.0 < rmse(moved, normal),
          "off-centre window: RMSE %.2f against the shifted picture, %.2f against the original"
          % (rmse(moved[:, :SIZE - dx], shifted[:, :SIZE - dx]), rmse(moved, normal)))

    # A renderer on the right half of a wide window: the volume appears there and only there.
    ren, rw = make_window(None)
    rw.SetSize(2 * SIZE, SIZE)
    ren.SetViewport(0.5, 0, 1, 1)
    vol, m = volume_for(data, prop)
    ren.AddVolume(vol)
    standard_view(ren)
    wide, _ = capture(rw)
    check(visible(wide[:, SIZE:]) > 0.2, "viewport: volume missing from its half")
    check(visible(wide[:, :SIZE], (0, 0, 0)) == 0.0, "viewport: volume drawn outside its viewport")
    check(m.GetLastImageSize()[0] == SIZE, "viewport: cast at the viewport's size")

    # Stereo: each eye gets its own projection, so the two eyes' images differ by a shift.
    eyes = {}
    for eye in ("Left", "Right"):
        ren, rw = make_window(None)
        vol, m = volume_for(data, prop)
        ren.AddVolume(vol)
        getattr(rw, "SetStereoTypeTo" + eye)()
        rw.StereoRenderOn()
        standard_view(ren)
        ren.GetActiveCamera().SetEyeAngle(6)
        eyes[eye], _ = capture(rw)
        check(visible(eyes[eye]) > 0.2, eye + " eye sees nothing")
    check(rmse(eyes["Left"], eyes["Right"]) > 2.0, "left and right eyes must differ")


def case_shading():
    v = blobs(40, seed=5)
    data = image_from(v.astype(np.float32), spacing=(1, 1, 1))
    arr, w2i, *_ = render_case(data, scalar_property(0, 1, opacity=0.9, threshold=0.4, shade=True))
    compare_baseline("shading", arr, w2i)
    # The same lighting as VTK's GPU mapper (measured RMSE 1.50 in 8-bit units).
    ren, rw = make_window(None)
    gm = vtkOpenGLGPUVolumeRayCastMapper()
    gm.SetSampleDistance(0.5)
    gm.AutoAdjustSampleDistancesOff()
    vol, _ = volume_for(data, scalar_property(0, 1, opacity=0.9, threshold=0.4, shade=True), gm)
    ren.AddVolume(vol)
    standard_view(ren)
    gpu, _ = capture(rw)
    check(rmse(arr, gpu) < 3.0, "shading differs from the GPU mapper's (RMSE %.2f)" % rmse(arr, gpu))
    # Gradient opacity: transparent where the field is flat (blob centres), opaque on the flanks.
    prop = scalar_property(0, 1, opacity=0.9, threshold=0.1)
    plain, *_ = render_case(data, prop)
    go = vtkPiecewiseFunction()
    go.AddPoint(0.0, 0.0)
    go.AddPoint(0.15, 1.0)
    prop.SetGradientOpacity(go)
    graded, w2i, *_ = render_case(data, prop)
    check(visible(graded) > 0.02 and rmse(graded, plain) > 2.0,
          "gradient opacity has no effect (RMSE %.2f)" % rmse(graded, plain))
    compare_baseline("gradient_opacity", graded, w2i)


def case_anisotropic():
    # Non-cubic, anisotropic, far from the origin, rotated by the image's direction matrix.
    z, y, x = np.mgrid[0:20, 0:33, 0:57].astype(np.float64)
    v = np.sin(x / 7.0) * np.cos(y / 5.0) + z / 20.0
    data = image_from(v.astype(np.float32), spacing=(0.5, 1.3, 2.9), origin=(1000, -500, 250))
    data.SetDirectionMatrix(0.8, -0.6, 0, 0.6, 0.8, 0, 0, 0, 1)
    arr, w2i, *_ = render_case(data, scalar_property(float(v.min()), float(v.max()), 0.4, 0.3))
    check(visible(arr) > 0.1, "anisotropic volume not visible")
    compare_baseline("anisotropic_off_origin", arr, w2i)


def case_octree_off_identical():
    for name, data, prop in (
            ("wavelet", wavelet(), scalar_property(37, 277, 0.3)),
            ("blobs_cell", image_from((blobs(32) * 200).astype(np.uint8), cells=True),
             scalar_property(0, 200, 0.6))):
        for mode in (0, 1, 2):
            a, *_ = render_case(data, prop, lambda m, mode=mode: m.SetCompositingMode(mode))
            b, *_ = render_case(data, prop, lambda m, mode=mode: (m.SetCompositingMode(mode),
                                                                 m.UseOctreeOff()))
            check(visible(a) > 0.05, name + ": not visible")
            check(np.array_equal(a, b), "%s mode %d: octree on and off differ" % (name, mode))


def rmse(a, b):
    return math.sqrt(float(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2)))


def case_peers():
    """A smooth scene against VTK's fixed-point and GPU mappers: close, within measured bounds."""
    data = wavelet(64)
    prop = scalar_property(37, 277, opacity=0.15, threshold=0.2)
    ours, w2i, *_ = render_case(data, prop, lambda m: m.SetSampleDistance(0.5))
    save_png(w2i, os.path.join(args.out, "peer_ours.png"))
    results = {}
    for label, cls in (("fixedpoint", vtkFixedPointVolumeRayCastMapper),
                       ("gpu", vtkOpenGLGPUVolumeRayCastMapper)):
        ren, rw = make_window(None)
        m = cls()
        m.SetSampleDistance(0.5)
        m.AutoAdjustSampleDistancesOff()
        if label == "fixedpoint":
            m.SetImageSampleDistance(1.0)
        vol, _ = volume_for(data, prop, m)
        ren.AddVolume(vol)
        standard_view(ren)
        arr, w2i = capture(rw)
        save_png(w2i, os.path.join(args.out, "peer_%s.png" % label))
        results[label] = rmse(ours, arr)
        print("RMSE ours vs %s: %.2f (8-bit units)" % (label, results[label]))
    # Measured 1.01 (fixed point) and 0.48 (GPU on Mesa llvmpipe), Debian 12, ParaView 5.11.
    check(results["fixedpoint"] < 2.0, "too far from the fixed-point mapper")
    check(results["gpu"] < 1.5, "too far from the GPU mapper")


def case_caching():
    data = wavelet()
    prop = scalar_property(37, 277, opacity=0.3)
    ren, rw = make_window(None)
    vol, m = volume_for(data, prop)
    ren.AddVolume(vol)
    standard_view(ren)
    progress = []
    m.AddObserver(vtkCommand.ProgressEvent, lambda o, e: progress.append(o.GetProgress()))
    rw.Render()
    check(len(progress) >= 10 and progress[-1] == 1.0 and progress == sorted(progress),
          "octree build reports progress: %s" % progress)
    check(m.GetNumberOfOctreeBuilds() == 1, "one build on the first frame")
    check(m.GetLastRaysCast() > 0 and not m.GetLastFrameWasCached(), "first frame casts")
    rw.Render()
    check(m.GetLastFrameWasCached() and m.GetLastRaysCast() == 0, "unchanged frame is redrawn from cache")
    ren.GetActiveCamera().Azimuth(5)
    rw.Render()
    check(not m.GetLastFrameWasCached() and m.GetNumberOfOctreeBuilds() == 1,
          "camera change casts again without rebuilding")
    # Colours, and opacities where they stay above zero, leave every cell's emptiness as it is:
    # the octree is kept (neither rebuilt nor re-derived), and the picture is a fresh mapper's.
    prop.GetRGBTransferFunction().AddRGBPoint(150, 1.0, 0.0, 1.0)
    prop.GetScalarOpacity().AddPoint(200, 0.5)
    edited, _ = capture(rw)
    check(not m.GetLastFrameWasCached() and m.GetNumberOfOctreeBuilds() == 1 and
          m.GetNumberOfOctreeReclassifications() == 0,
          "colour / non-zero opacity edit keeps the octree (builds %d, re-derivations %d)"
          % (m.GetNumberOfOctreeBuilds(), m.GetNumberOfOctreeReclassifications()))
    fresh_ren, fresh_rw = make_window(None)
    fresh_ren.AddVolume(volume_for(data, prop)[0])
    fresh_ren.SetActiveCamera(ren.GetActiveCamera())
    fresh, _ = capture(fresh_rw)
    check(np.array_equal(edited, fresh), "kept octree: the picture differs from a fresh mapper's")
    # Opacity that becomes non-zero where it was zero: re-derived, not rebuilt.
    prop.GetScalarOpacity().AddPoint(80, 0.2)
    rw.Render()
    check(m.GetNumberOfOctreeBuilds() == 1 and m.GetNumberOfOctreeReclassifications() == 1,
          "transfer-function change re-derives, does not rebuild")
    data.GetPointData().GetScalars().Modified()
    rw.Render()
    check(m.GetNumberOfOctreeBuilds() == 2, "data change rebuilds")
    # Moving a clipping plane already in the mapper's collection must not reuse the cached image.
    plane = vtkPlane()
    plane.SetOrigin(0, 0, 0)
    plane.SetNormal(1, 0, 0)
    planes = vtkPlaneCollection()
    planes.AddItem(plane)
    m.SetClippingPlanes(planes)
    rw.Render()
    plane.SetOrigin(5, 0, 0)
    rw.Render()
    check(not m.GetLastFrameWasCached(), "a moved clipping plane must recast")
    m.RemoveAllClippingPlanes()
    rw.Render()
    # Interactive frames: coarser image; still frames: full size.
    rw.SetDesiredUpdateRate(30.0)
    rw.Render()
    small = m.GetLastImageSize()
    rw.SetDesiredUpdateRate(0.0001)
    rw.Render()
    full = m.GetLastImageSize()
    check(full[0] == SIZE and small[0] == SIZE // 2,
          "interactive image %s, still image %s" % (small, full))


def case_depth():
    """First hit writes the voxels' depth; the translucent modes leave the depth buffer alone."""
    data = image_from((blobs(32) * 200).astype(np.uint8), cells=True)
    prop = scalar_property(0, 200, 0.6)
    for mode in (0, 2):
        ren, rw = make_window(None)
        vol, m = volume_for(data, prop)
        m.SetCompositingMode(mode)
        ren.AddVolume(vol)
        standard_view(ren)
        rw.Render()
        z = vtk_to_numpy(_zbuf(rw))
        if mode == 2:
            check(float(np.mean(z < 1.0)) > 0.02, "first hit wrote no depth")
        else:
            check(float(np.mean(z < 1.0)) == 0.0, "translucent mode wrote depth")


def _zbuf(rw):
    from vtkmodules.vtkCommonCore import vtkFloatArray
    a = vtkFloatArray()
    rw.GetZbufferData(0, 0, SIZE - 1, SIZE - 1, a)
    return a


def case_depth_peeling():
    """Translucent geometry with depth peeling on: warned once, peeling of volumes turned off, and
    from then on the same picture as without peeling (the volume drawn once per frame)."""
    data = wavelet()
    prop = scalar_property(37, 277, opacity=0.2)

    def scene(peel):
        ren, rw = make_window(None)
        vol, m = volume_for(data, prop)
        ren.AddVolume(vol)
        s = vtkSphereSource()
        s.SetRadius(15)
        s.SetCenter(38, 0, 0)
        s.SetThetaResolution(32)
        s.SetPhiResolution(32)
        pm = vtkPolyDataMapper()
        pm.SetInputConnection(s.GetOutputPort())
        a = vtkActor()
        a.SetMapper(pm)
        a.GetProperty().SetOpacity(0.5)
        a.GetProperty().SetColor(1, 1, 0.8)
        ren.AddActor(a)
        ren.SetUseDepthPeeling(peel)
        ren.SetUseDepthPeelingForVolumes(peel)
        standard_view(ren, 0, 0)
        return ren, rw

    ren, rw = scene(1)
    rw.Render()
    check(not ren.GetUseDepthPeelingForVolumes(), "peeling of volumes should be turned off")
    peeled, w2i = capture(rw)
    ren2, rw2 = scene(0)
    plain, _ = capture(rw2)
    check(visible(peeled) > 0.2, "volume missing after depth peeling")
    err = rmse(peeled, plain)
    print("RMSE with depth peeling vs without: %.3f" % err)
    check(err < 1.0, "depth peeling changes the picture (RMSE %.3f)" % err)
    # The translucent sphere shows where it is alone (right of the volume).
    row = SIZE // 2
    right = peeled[row, int(SIZE * 0.72)].astype(float)
    check(right.mean() > 60, "translucent sphere not drawn")
    compare_baseline("depth_peeling", peeled, w2i)


def case_pack_voxel_colors():
    """vtkPackVoxelColors bakes the classification: the packed volume renders like the scalar one
    (cell data, so both are exact per voxel; differences are the 8-bit quantisation)."""
    from octreevolume.OctreeVolumeFilters import vtkPackVoxelColors
    data = image_from((blobs(32) * 200).astype(np.float32), cells=True)
    prop = scalar_property(0, 200, opacity=0.6, threshold=0.3)
    scalar_img, *_ = render_case(data, prop)
    pack = vtkPackVoxelColors()
    pack.SetInputData(data)
    pack.SetInputArrayToProcess(0, 0, 0, 1, "values")  # 1 = cell data
    pack.SetColorMap(prop.GetRGBTransferFunction())
    pack.SetOpacityFunction(prop.GetScalarOpacity())
    pack.Update()
    out = pack.GetOutput()
    arr = out.GetCellData().GetArray("PackedRGBA")
    check(arr is not None and arr.GetDataTypeAsString() == "unsigned int", "packed array missing")
    words = vtk_to_numpy(arr)
    values = vtk_to_numpy(data.GetCellData().GetArray("values"))
    check(bool(np.all(words[values < 0.3 * 200 - 1e-3] == 0)), "transparent voxels must be 0")
    check(bool(np.all((words[values > 0.5 * 200] >> 24) > 0)), "visible voxels need alpha > 0")
    direct = vtkVolumeProperty()
    direct.IndependentComponentsOff()
    direct.SetScalarOpacityUnitDistance(prop.GetScalarOpacityUnitDistance())
    packed_img, w2i, *_ = render_case(out, direct)
    err = rmse(scalar_img, packed_img)
    print("RMSE packed vs scalar rendering: %.3f" % err)
    check(visible(packed_img) > 0.05, "packed volume not visible")
    check(err < 0.5, "packed volume renders differently (RMSE %.3f)" % err)
    compare_baseline("pack_voxel_colors", packed_img, w2i)


CASES = {
    "modes": case_modes,
    "input_kinds": case_input_kinds,
    "sphere_inside": case_sphere_inside,
    "cropping_clipping": case_cropping_and_clipping,
    "views": case_views,
    "shading": case_shading,
    "anisotropic": case_anisotropic,
    "octree_off_identical": case_octree_off_identical,
    "peers": case_peers,
    "caching": case_caching,
    "depth": case_depth,
    "depth_peeling": case_depth_peeling,
    "pack_voxel_colors": case_pack_voxel_colors,
}

os.makedirs(args.out, exist_ok=True)
CASES[args.case]()
finish()
