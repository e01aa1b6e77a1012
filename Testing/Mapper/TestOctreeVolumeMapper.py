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
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))

import numpy as np  # noqa: E402
import ovtest  # noqa: E402
from ovtest import (blobs, capture, check, finish, image_from, rmse, save_png,  # noqa: E402
                    scalar_property, standard_view, visible, wavelet)
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkCommand  # noqa: E402
from vtkmodules.vtkCommonDataModel import (  # noqa: E402
    vtkImageData, vtkPiecewiseFunction, vtkPlane, vtkPlaneCollection)
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkActor, vtkPolyDataMapper, vtkVolumeProperty  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
import vtkmodules.vtkRenderingVolumeOpenGL2  # noqa: E402,F401
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper  # noqa: E402
from vtkmodules.vtkRenderingVolumeOpenGL2 import vtkOpenGLGPUVolumeRayCastMapper  # noqa: E402

SIZE = 256


def make_window(_=None):
    return ovtest.render_window(SIZE)


def volume_for(data, prop, mapper=None):
    mapper = mapper or vtkOctreeVolumeMapper()
    return ovtest.volume_of(data, prop, mapper), mapper


def fresh_frame(data, prop, camera):
    """What a new mapper, in a new window, draws of a copy of `data` from `camera`."""
    copy = vtkImageData()
    copy.DeepCopy(data)
    ren, rw = make_window(None)
    ren.AddVolume(volume_for(copy, prop)[0])
    ren.SetActiveCamera(camera)
    return capture(rw)[0]


def compare_baseline(name, arr, w2i, max_rmse=1.0, max_bad_fraction=0.002):
    """Saves <out>/<name>.png and compares it with <baselines>/<name>.png."""
    os.makedirs(args.out, exist_ok=True)
    out = os.path.join(args.out, name + ".png")
    save_png(w2i, out)
    err = ovtest.compare_baseline(out, os.path.join(args.baselines, name + ".png"),
                                  args.update_baselines, max_rmse, max_bad_fraction)
    check(err is None, err)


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
    # A gradient-opacity function of 1 everywhere (what vtkVolumeProperty::GetGradientOpacity
    # makes for a property without one, e.g. after DeepCopy) is no gradient opacity: the same
    # image as the property without it, and a non-constant function still applies.
    copied = vtkVolumeProperty()
    copied.DeepCopy(scalar_property(0, 1, opacity=0.9, threshold=0.1))
    copied.GetGradientOpacity()
    check(copied.HasGradientOpacity(), "DeepCopy made no gradient-opacity function")
    ones, *_ = render_case(data, copied)
    check(np.array_equal(ones, plain), "a gradient opacity of 1 changes the image (RMSE %.3f)"
          % rmse(ones, plain))
    copied.GetGradientOpacity().AddPoint(0.5, 0.0)
    halved, *_ = render_case(data, copied)
    check(rmse(halved, plain) > 0.5, "a non-constant gradient opacity has no effect (RMSE %.3f)"
          % rmse(halved, plain))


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
    fresh = fresh_frame(data, prop, ren.GetActiveCamera())
    check(np.array_equal(edited, fresh), "kept octree: the picture differs from a fresh mapper's")
    # Opacity that becomes non-zero where it was zero: re-derived, not rebuilt.
    prop.GetScalarOpacity().AddPoint(80, 0.2)
    rederived, _ = capture(rw)
    check(m.GetNumberOfOctreeBuilds() == 1 and m.GetNumberOfOctreeReclassifications() == 1,
          "transfer-function change re-derives, does not rebuild")
    # Blocks that became non-empty get their adaptive-step figures then (computed lazily).
    fresh = fresh_frame(data, prop, ren.GetActiveCamera())
    check(np.array_equal(rederived, fresh), "re-derived octree: the picture differs from a fresh mapper's")
    # An edit that only empties cells computes no figures (Octree::LastReclassifyGained); one that
    # makes cells non-empty again computes those missing: both pictures are a fresh mapper's.
    prop.GetScalarOpacity().RemovePoint(80)
    shrunk, _ = capture(rw)
    check(m.GetNumberOfOctreeReclassifications() == 2, "opacity zero again re-derives")
    fresh = fresh_frame(data, prop, ren.GetActiveCamera())
    check(np.array_equal(shrunk, fresh), "emptied cells: the picture differs from a fresh mapper's")
    check(not np.array_equal(shrunk, rederived), "the emptied cells change the picture")
    prop.GetScalarOpacity().AddPoint(60, 0.25)
    grown, _ = capture(rw)
    check(m.GetNumberOfOctreeReclassifications() == 3, "opacity non-zero again re-derives")
    fresh = fresh_frame(data, prop, ren.GetActiveCamera())
    check(np.array_equal(grown, fresh), "cells non-empty again: the picture differs from a fresh mapper's")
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


def case_contexts():
    """OpenGL objects belong to the window they were made in: one mapper drawn in window A, then
    in window B, then in A again (A's objects released in A's context, new ones made), then A
    destroyed while the mapper lives on in B. Every frame equals the first, and no OpenGL error
    is logged (CTest also fails on one in the output)."""
    messages = ovtest.Messages()
    data = wavelet()
    prop = scalar_property(37, 277, opacity=0.3)
    mapper = vtkOctreeVolumeMapper()
    vol = ovtest.volume_of(data, prop, mapper)
    windows = []
    for _ in range(2):
        ren, rw = make_window(None)
        ren.AddVolume(vol)
        standard_view(ren)
        windows.append((ren, rw))
    reference, _ = capture(windows[0][1])
    reference = reference.copy()
    check(visible(reference) > 0.2, "contexts: volume not visible")
    for step, w in enumerate((1, 0, 1, 0, 1)):
        arr, _ = capture(windows[w][1])
        check(np.array_equal(arr, reference), "contexts: frame %d (window %s) differs, RMSE %.3f"
              % (step, "AB"[w], rmse(arr, reference)))
    # Window A goes (its renderer releases the volume's resources there); B draws on.
    windows[0][0].RemoveVolume(vol)
    windows[0][1].Finalize()
    del windows[0]
    arr, _ = capture(windows[0][1])
    check(np.array_equal(arr, reference), "contexts: frame after A was destroyed differs")
    # A cached frame after the objects were released with their window redraws from the image.
    windows[0][1].Render()
    windows[0][1].Render()
    check(mapper.GetLastFrameWasCached(), "contexts: unchanged frame recast")
    mapper.ReleaseGraphicsResources(windows[0][1])
    arr, _ = capture(windows[0][1])
    check(np.array_equal(arr, reference), "contexts: frame after ReleaseGraphicsResources differs")
    check(not messages.gl_errors(), "contexts: OpenGL errors %s" % messages.gl_errors())


def case_nonempty_cells():
    """CountNonEmptyCells (the automatic replication layout's cost) is the octree's own count:
    packed RGBA cells with alpha > 0 exactly; scalar point data between the exact count of cells
    whose corners reach the visible range and that count with the range widened by one table
    entry (the octree's test is conservative by up to one entry); -1 for what cannot render."""
    n = 24
    v = blobs(n, seed=11)
    rgba = np.zeros((n, n, n, 4), np.uint8)
    rgba[..., 0] = 200
    rgba[..., 3] = np.where(v > 0.5, 90, 0)
    direct = vtkVolumeProperty()
    direct.IndependentComponentsOff()
    m = vtkOctreeVolumeMapper()
    count = m.CountNonEmptyCells(image_from(rgba, cells=True), direct)
    print("packed: %d non-empty cells, %d voxels with alpha > 0" % (count, int(np.sum(v > 0.5))))
    check(count == int(np.sum(v > 0.5)), "packed: %d non-empty cells, expected %d"
          % (count, int(np.sum(v > 0.5))))
    prop = scalar_property(0, 1, opacity=0.5, threshold=0.4)  # opacity > 0 above 0.4
    resolution = m.GetTransferFunctionResolution()
    corners = np.stack([v[a:n - 1 + a, b:n - 1 + b, c:n - 1 + c]
                        for a in (0, 1) for b in (0, 1) for c in (0, 1)])
    exact = int(np.sum(corners.max(axis=0) > 0.4))
    widened = int(np.sum(corners.max(axis=0) > 0.4 - 1.0 / (resolution - 1)))
    count = m.CountNonEmptyCells(image_from(v.astype(np.float32)), prop)
    print("scalars: %d non-empty cells, exact %d, widened by one entry %d" % (count, exact, widened))
    check(exact <= count <= widened, "scalars: %d non-empty cells outside [%d, %d]"
          % (count, exact, widened))
    check(m.CountNonEmptyCells(ovtest.image_from(np.ones((4, 4, 4, 5), np.float32)), prop) == -1,
          "an array of 5 components must count -1")
    check(m.GetNumberOfOctreeBuilds() == 0, "counting must leave the mapper's own octree alone")


def case_voxel_edits():
    """VoxelsModified(): values written into the array in place render exactly like a fresh mapper
    on the edited data, with the octree updated instead of rebuilt: point data, cell data and a
    type read through a double copy, with and without Modified() on the array; an edit of more
    than 1/64 of the voxels rebuilds."""
    n = 32
    for tag, dtype, cells, modified in (("uint8 points", np.uint8, False, False),
                                        ("float32 cells", np.float32, True, True),
                                        ("uint32 points (double copy)", np.uint32, False, True)):
        data = image_from((blobs(n, seed=2) * 200).astype(dtype), cells=cells)
        prop = scalar_property(0, 200, 0.5, threshold=0.3)
        ren, rw = make_window(None)
        vol, m = volume_for(data, prop)
        ren.AddVolume(vol)
        standard_view(ren)
        before, _ = capture(rw)
        before = before.copy()
        array = (data.GetCellData() if cells else data.GetPointData()).GetScalars()
        voxels = vtk_to_numpy(array).reshape(n, n, n)  # the array's own memory, [z, y, x]
        voxels[4:7, 22:27, 3:7] = 190       # a bright box where there was nothing
        voxels[14:18, 14:18, 14:18] = 0     # part of a blob cleared
        m.VoxelsModified(3, 6, 22, 26, 4, 6)
        m.VoxelsModified(14, 17, 14, 17, 14, 17)
        if modified:
            array.Modified()
        edited, _ = capture(rw)
        edited = edited.copy()
        check(m.GetNumberOfOctreeBuilds() == 1 and m.GetNumberOfOctreeUpdates() == 1 and
              m.GetNumberOfUpdatedVoxels() == 4 * 5 * 3 + 4 ** 3,
              "%s: builds %d, updates %d, voxels %d" % (tag, m.GetNumberOfOctreeBuilds(),
                                                       m.GetNumberOfOctreeUpdates(),
                                                       m.GetNumberOfUpdatedVoxels()))
        fresh = fresh_frame(data, prop, ren.GetActiveCamera())
        print("%s: edit changed the picture by RMSE %.2f; against a rebuild %.4f"
              % (tag, rmse(edited, before), rmse(edited, fresh)))
        check(rmse(edited, before) > 1.0, "%s: the edit does not show" % tag)
        check(np.array_equal(edited, fresh), "%s: the edited volume differs from a rebuild" % tag)
    # Most of the volume at once: rebuilt, and still right.
    voxels[:, :, :] = np.flip(voxels, axis=0).copy()
    m.VoxelsModified(0, n - 1, 0, n - 1, 0, n - 1)
    flipped, _ = capture(rw)
    fresh = fresh_frame(data, prop, ren.GetActiveCamera())
    check(m.GetNumberOfOctreeBuilds() == 2 and m.GetNumberOfOctreeUpdates() == 1,
          "a whole-volume edit must rebuild (builds %d)" % m.GetNumberOfOctreeBuilds())
    check(np.array_equal(flipped, fresh), "the rebuilt volume differs from a fresh mapper's")


def case_multicomponent():
    """Multi-component arrays through the mapper in a VTK window: the magnitude of a 3-component
    float32 array (SetVectorModeToMagnitude) and one component draw as the one-component arrays
    of those quantities do; without a vector mode such an array draws nothing and says why, once;
    4 unsigned char components as point data with IndependentComponents off follow VTK's
    semantics (colour from 0-2, opacity from the opacity function at component 3 with component
    3's unit distance), as VTK's GPU mapper draws them; as cell data they stay RGBA voxels."""
    n = 32
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float64) / (n - 1)
    vec = np.stack([np.sin(3 * x) * (1 - y), np.cos(2 * y + z) * x, z * z - 0.3 * y], axis=3)
    vec = vec.astype(np.float32)
    prop = scalar_property(0.0, 1.2, opacity=0.5, threshold=0.3)
    for mode, quantity in (("magnitude", np.sqrt(np.sum(vec.astype(np.float64) ** 2, axis=3))),
                           ("component", vec[..., 1].astype(np.float64))):
        def conf(m, mode=mode):
            if mode == "magnitude":
                m.SetVectorModeToMagnitude()
            else:
                m.SetVectorModeToComponent()
                m.SetVectorComponent(1)
        ours, w2i, *_ = render_case(image_from(vec), prop, conf)
        reference, *_ = render_case(image_from(quantity), prop)
        print("%s: RMSE %.4f against the one-component array of it" % (mode, rmse(ours, reference)))
        check(visible(ours) > 0.05, mode + ": nothing visible")
        check(np.array_equal(ours, reference), mode + ": differs from its one-component array")
        compare_baseline("vector_" + mode, ours, w2i)
    # Without a vector mode 2-4 components are independent components (case
    # independent_components); five draw nothing and say why, once.
    messages = ovtest.Messages()
    five = np.concatenate([vec, vec[..., :2]], axis=3)
    none, *_ = render_case(image_from(five), prop)
    check(visible(none) == 0.0, "five components without a vector mode: nothing is drawn")
    check(len(messages.errors) == 1 and "VectorMode DISABLED" in messages.errors[0],
          "five components without a vector mode: one error naming it (%s)" % messages.errors)
    # RGBA point data, VTK's semantics, against VTK's GPU mapper.
    rgba = np.zeros((n, n, n, 4), np.uint8)
    rgba[..., 0] = (255 * x).astype(np.uint8)
    rgba[..., 1] = (255 * y).astype(np.uint8)
    rgba[..., 2] = 160
    rgba[..., 3] = (255 * np.clip(1.5 - 2 * np.sqrt((x - .5) ** 2 + (y - .5) ** 2 + (z - .5) ** 2),
                                  0, 1)).astype(np.uint8)
    direct = vtkVolumeProperty()
    direct.IndependentComponentsOff()
    otf = vtkPiecewiseFunction()
    otf.AddPoint(0, 0.0)
    otf.AddPoint(80, 0.0)
    otf.AddPoint(255, 0.6)
    direct.SetScalarOpacity(otf)
    direct.SetScalarOpacityUnitDistance(3, 2.0)  # the opacity component's
    direct.SetInterpolationTypeToLinear()
    ours, w2i, *_ = render_case(image_from(rgba), direct, lambda m: m.SetSampleDistance(0.5))
    gpu_mapper = vtkOpenGLGPUVolumeRayCastMapper()
    gpu_mapper.SetSampleDistance(0.5)
    gpu_mapper.AutoAdjustSampleDistancesOff()
    ren, rw = make_window(None)
    ren.AddVolume(volume_for(image_from(rgba), direct, gpu_mapper)[0])
    standard_view(ren)
    gpu, _ = capture(rw)
    e = rmse(ours, gpu)
    print("RGBA point data: RMSE %.2f against the GPU mapper" % e)
    check(visible(ours) > 0.1, "RGBA point data: nothing visible")
    check(e < 1.5, "RGBA point data differs from the GPU mapper (RMSE %.2f)" % e)
    compare_baseline("rgba8_point", ours, w2i)


def case_blend_modes():
    """Maximum and minimum intensity projections against VTK's fixed-point and GPU mappers, point
    and cell data. In the "window" scenes the opacity function is zero above 210 (and below 61);
    the cell scenes hold a cube of 260 (for the maximum) or 40 (for the minimum) inside values of
    100-150: the octree calls the cube empty, and a projection that skipped it would draw the
    surrounding values where VTK's mappers draw a hole."""
    from vtkmodules.vtkRenderingVolume import vtkVolumeMapper
    point = wavelet(48)
    ramp = scalar_property(37, 277, opacity=0.9, threshold=0.1)
    window = scalar_property(37, 277, opacity=0.9, threshold=0.1)
    window.GetScalarOpacity().AddPoint(200, 0.9)
    window.GetScalarOpacity().AddPoint(210, 0.0)
    window.GetScalarOpacity().AddPoint(277, 0.0)
    cell_window = scalar_property(37, 277, opacity=0.9, threshold=0.1)
    cell_window.DeepCopy(window)
    cell_window.SetInterpolationTypeToNearest()  # the GPU mapper then samples cells as cells
    background = vtk_to_numpy(wavelet(32).GetPointData().GetScalars()).reshape(32, 32, 32)
    background = 100 + (background - 37) * (50 / 240.0)

    def cube_cells(value):
        v = background.copy()
        v[10:22, 10:22, 10:22] = value
        return image_from(v, cells=True)

    MAX, MIN = vtkVolumeMapper.MAXIMUM_INTENSITY_BLEND, vtkVolumeMapper.MINIMUM_INTENSITY_BLEND
    scenes = (("max_ramp", MAX, point, ramp), ("min_ramp", MIN, point, ramp),
              ("max_window", MAX, point, window), ("min_window", MIN, point, window),
              ("max_cells", MAX, cube_cells(260), cell_window),
              ("min_cells", MIN, cube_cells(40), cell_window))
    worst = {}
    for scene, blend, data, prop in scenes:
        name = "blend_" + scene
        ours, w2i, m, *_ = render_case(data, prop, lambda m, b=blend: (
            m.SetBlendMode(b), m.SetSampleDistance(0.5)))
        save_png(w2i, os.path.join(args.out, name + ".png"))
        check(visible(ours) > 0.05, name + ": not visible")
        for peer, cls in (("fixedpoint", vtkFixedPointVolumeRayCastMapper),
                          ("gpu", vtkOpenGLGPUVolumeRayCastMapper)):
            if peer == "fixedpoint" and "cells" in scene:
                continue  # the fixed-point mapper renders cell data as points
            ren, rw = make_window(None)
            pm = cls()
            pm.SetBlendMode(blend)
            pm.SetSampleDistance(0.5)
            pm.AutoAdjustSampleDistancesOff()
            if peer == "fixedpoint":
                pm.SetImageSampleDistance(1.0)
            vol, _ = volume_for(data, prop, pm)
            ren.AddVolume(vol)
            standard_view(ren)
            arr, w2i = capture(rw)
            save_png(w2i, os.path.join(args.out, "%s_%s.png" % (name, peer)))
            e = rmse(ours, arr)
            worst[peer] = max(worst.get(peer, 0.0), e)
            print("%s: RMSE ours vs %s %.2f (8-bit units)" % (name, peer, e))
            # Measured 0.77-1.80 on points, 1.56-2.61 on cells (the GPU mapper steps through the
            # cells, so the rim of the hole differs; skipping the cube gives 8.9 and 16.2),
            # Debian 12, ParaView 5.11, GPU: Mesa llvmpipe.
            bound = 3.5 if "cells" in scene else 2.5
            check(e < bound, "%s: too far from the %s mapper (%.2f)" % (name, peer, e))
    # Composite after a round trip through another blend mode: the same image.
    a, *_ = render_case(point, ramp)
    b, *_ = render_case(point, ramp, lambda m: (m.SetBlendModeToMaximumIntensity(),
                                                 m.SetBlendModeToComposite()))
    check(np.array_equal(a, b), "composite after a blend-mode round trip differs")
    print("worst RMSE: %s" % worst)


def independent_property(n, weights, shade=False):
    """A vtkVolumeProperty with IndependentComponents on and `n` components, each with its own
    colour ramp, opacity threshold, unit distance and the given weight."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    from vtkmodules.vtkRenderingCore import vtkColorTransferFunction
    colours = ((1.0, 0.25, 0.1), (0.1, 0.9, 0.3), (0.2, 0.35, 1.0), (0.9, 0.9, 0.2))
    p = vtkVolumeProperty()
    p.IndependentComponentsOn()
    p.SetInterpolationTypeToLinear()
    for c in range(n):
        ctf = vtkColorTransferFunction()
        r, g, b = colours[c]
        ctf.AddRGBPoint(0.0, 0.3 * r, 0.3 * g, 0.3 * b)
        ctf.AddRGBPoint(1.0, r, g, b)
        otf = vtkPiecewiseFunction()
        otf.AddPoint(0.0, 0.0)
        otf.AddPoint(0.35 + 0.1 * c, 0.0)
        otf.AddPoint(1.0, 0.35 + 0.1 * c)
        p.SetColor(c, ctf)
        p.SetScalarOpacity(c, otf)
        p.SetScalarOpacityUnitDistance(c, 1.0 + 0.5 * c)
        p.SetComponentWeight(c, weights[c])
        if shade:  # the same lighting for every component (the kernel lights with 0's)
            p.SetShade(c, 1)
            p.SetAmbient(c, 0.2)
            p.SetDiffuse(c, 0.8)
            p.SetSpecular(c, 0.2)
    return p


def peer_frame(data, prop, cls, sample_distance=0.5):
    """What VTK's GPU or fixed-point mapper draws of `data` in the standard view."""
    ren, rw = make_window(None)
    m = cls()
    m.SetSampleDistance(sample_distance)
    m.AutoAdjustSampleDistancesOff()
    if cls is vtkFixedPointVolumeRayCastMapper:
        m.SetImageSampleDistance(1.0)
    ren.AddVolume(volume_for(data, prop, m)[0])
    close_view(ren)
    return capture(rw)


def close_view(ren):
    """The standard view, zoomed so that the blobs fill most of the image."""
    standard_view(ren, zoom=2.2)


def case_independent_components():
    """Independent components with functions of their own (IndependentComponents on, the vector
    mode disabled: vtkSmartVolumeMapper's default): 2, 3 and 4 float32 components of three
    overlapping blob fields, each with its own colour, opacity, unit distance and weight, against
    VTK's GPU mapper and fixed-point mapper on the same data (weights 1 and 0, where both VTK
    mappers agree on the rule; weight 0.5 against the GPU mapper only), lit against the GPU
    mapper; a component of weight 0 draws as the others alone; the octree skips only where
    every weighted component is transparent."""
    n = 32
    fields = [blobs(n, seed=s).astype(np.float32) for s in (3, 7, 11, 5)]
    results, gpu3 = [], []
    for ncomp, weights, shade, peers in (
            (3, (1, 1, 1), False, ("gpu", "fixedpoint")),
            (2, (1, 1), False, ()),
            (4, (1, 1, 1, 1), False, ("gpu",)),
            (3, (1, 0.5, 1), False, ("gpu",)),
            (2, (1, 1), True, ("gpu",))):
        data = image_from(np.stack(fields[:ncomp], axis=3))
        prop = independent_property(ncomp, weights, shade)
        tag = "%d components, weights %s%s" % (ncomp, weights, ", lit" if shade else "")
        messages = ovtest.Messages()
        ours, w2i, m, *_ = render_case(data, prop, lambda m: m.SetSampleDistance(0.5),
                                       view=close_view)
        check(not messages.errors and not messages.warnings,
              "%s: messages %s %s" % (tag, messages.errors, messages.warnings))
        check(visible(ours) > 0.05, tag + ": nothing visible")
        for peer in peers:
            cls = vtkOpenGLGPUVolumeRayCastMapper if peer == "gpu" else \
                vtkFixedPointVolumeRayCastMapper
            arr, pw2i = peer_frame(data, prop, cls)
            e = rmse(ours, arr)
            if peer == "gpu" and ncomp == 3 and not shade:
                gpu3.append(arr)
            results.append((tag, peer, e))
            print("%s: RMSE %.2f against the %s mapper" % (tag, e, peer))
            if ncomp == 3 and weights == (1, 1, 1) and not shade:
                save_png(w2i, os.path.join(args.out, "independent_ours.png"))
                save_png(pw2i, os.path.join(args.out, "independent_%s.png" % peer))
            # Measured 0.24-0.29 (GPU, Mesa llvmpipe) and 0.67 (fixed point) unlit; 2 components
            # lit 4.95: each component lit alone differs from the GPU mapper by 3.2-3.5 on these
            # fields in this view (the kernel's shading against the GPU's, as for a one-component
            # array of the same field), the two together add up. (3 lit: 5.79, but 35 s more.)
            bound = (6.0 if shade else 1.0) if peer == "gpu" else 1.5
            check(e < bound, "%s: RMSE %.2f against the %s mapper (bound %.1f)"
                  % (tag, e, peer, bound))
        if ncomp == 3 and weights == (1, 1, 1) and not shade:
            compare_baseline("independent_3", ours, w2i)
    # The comparison tells the weights apart: weights (1, 1, 1) and (1, 0.5, 1) differ by far
    # more than the bound.
    e = rmse(gpu3[0], gpu3[1])
    print("GPU mapper, weights (1, 1, 1) against (1, 0.5, 1): RMSE %.2f" % e)
    check(e > 3.0, "weights (1, 1, 1) and (1, 0.5, 1) too alike to test (RMSE %.2f)" % e)
    # Weight 0 on component 1: the same picture as components 0 and 2 alone.
    data = image_from(np.stack(fields[:3], axis=3))
    without, *_ = render_case(data, independent_property(3, (1, 0, 1)))
    pair = independent_property(2, (1, 1))
    # component 2's functions moved to index 1
    three = independent_property(3, (1, 1, 1))
    pair.SetColor(1, three.GetRGBTransferFunction(2))
    pair.SetScalarOpacity(1, three.GetScalarOpacity(2))
    pair.SetScalarOpacityUnitDistance(1, three.GetScalarOpacityUnitDistance(2))
    alone, *_ = render_case(image_from(np.stack([fields[0], fields[2]], axis=3)), pair)
    e = rmse(without, alone)
    print("weight 0 on component 1 against components 0 and 2 alone: RMSE %.4f" % e)
    check(np.array_equal(without, alone), "weight 0: differs from the other components alone")
    all3, *_ = render_case(data, three)
    check(rmse(all3, without) > 1.0, "component 1 does not show with weight 1")
    # The octree: empty only where every weighted component is transparent.
    m = vtkOctreeVolumeMapper()
    counts = []
    for c in range(3):
        single = ovtest.scalar_property(0, 1)
        single.SetColor(three.GetRGBTransferFunction(c))
        single.SetScalarOpacity(three.GetScalarOpacity(c))
        counts.append(m.CountNonEmptyCells(image_from(fields[c]), single))
    together = m.CountNonEmptyCells(data, three)
    print("non-empty cells: components %s, together %d" % (counts, together))
    check(max(counts) < together <= sum(counts), "octree of independent components: %d for %s"
          % (together, counts))


def table_2d(w, h, fn):
    """A 2-D transfer function for vtkVolumeProperty.SetTransferFunction2D: w x h float RGBA
    entries, fn(u, v) -> (r, g, b, a) at the texel centres, u and v in [0, 1]."""
    from vtkmodules.vtkCommonCore import vtkFloatArray
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    a = vtkFloatArray()
    a.SetNumberOfComponents(4)
    for j in range(h):
        for i in range(w):
            a.InsertNextTuple4(*fn((i + 0.5) / w, (j + 0.5) / h))
    img.GetPointData().SetScalars(a)
    return img


def case_transfer2d():
    """The 2-D transfer function (TF_2D) against VTK's GPU mapper in a VTK window, with the
    sample distance vtkSmartVolumeMapper gives it ("Volume"): scalar x gradient magnitude (a
    table that shows only the blobs' steep flanks), and scalar x a second point array; leaving
    TF_2D draws the 1-D functions again, exactly as a fresh mapper does."""
    n = 32
    field = blobs(n, seed=5).astype(np.float32)
    data = image_from(field)
    x = np.mgrid[0:n, 0:n, 0:n][2]
    second = (0.5 + 0.5 * np.sin(x / 3.0)).astype(np.float32).reshape(-1)
    from vtkmodules.util.numpy_support import numpy_to_vtk
    arr2 = numpy_to_vtk(second, deep=1)
    arr2.SetName("second")
    data.GetPointData().AddArray(arr2)
    one_d = scalar_property(0, 1, opacity=0.3)

    def prop_2d(table):
        p = scalar_property(0, 1, opacity=0.3)
        p.SetTransferFunction2D(table)
        p.SetTransferFunctionModeTo2D()
        return p
    steep = table_2d(48, 32, lambda u, v: (u, 0.4 + 0.6 * v, 1 - u,
                                           0.12 if u > 0.2 and v > 0.25 else 0.0))
    banded = table_2d(48, 16, lambda u, v: (1.0, v, 0.2, 0.1 if u > 0.15 and v > 0.5 else 0.01))
    for name, table, yarray in (("gradient", steep, None), ("second_array", banded, "second")):
        prop = prop_2d(table)
        messages = ovtest.Messages()

        def conf(m, yarray=yarray):
            m.SetSampleDistance(0.25)  # the thin steep shells band at 0.5 (3.9/255)
            m.SetTransfer2DYAxisArray(yarray)
        ours, w2i, m, ren0, rw0, _ = render_case(data, prop, conf, view=close_view)
        check(not messages.errors and not messages.warnings,
              "%s: messages %s %s" % (name, messages.errors, messages.warnings))
        ren, rw = make_window(None)
        g = vtkOpenGLGPUVolumeRayCastMapper()
        g.AutoAdjustSampleDistancesOff()
        g.LockSampleDistanceToInputSpacingOn()
        g.SetTransfer2DYAxisArray(yarray)
        ren.AddVolume(volume_for(data, prop, g)[0])
        close_view(ren)
        gpu, gw2i = capture(rw)
        save_png(w2i, os.path.join(args.out, "transfer2d_%s_ours.png" % name))
        save_png(gw2i, os.path.join(args.out, "transfer2d_%s_gpu.png" % name))
        e = rmse(ours, gpu)
        print("2-D transfer function, y = %s: RMSE %.2f against the GPU mapper, %.1f %% visible"
              % (name, e, 100 * visible(ours)))
        check(visible(ours) > 0.05, name + ": nothing visible")
        check(e < TF2D_BOUNDS[name], "%s: RMSE %.2f against the GPU mapper (bound %.1f)"
              % (name, e, TF2D_BOUNDS[name]))
        # The same mapper back in TF_1D: the 1-D picture of a fresh mapper, bit for bit.
        prop.SetTransferFunctionModeTo1D()
        back, _ = capture(rw0)
        again, *_ = render_case(data, one_d, lambda m: m.SetSampleDistance(0.25), view=close_view)
        check(np.array_equal(back, again), name + ": TF_1D after TF_2D differs from a fresh 1-D")
        check(rmse(back, ours) > 3.0, name + ": the 2-D picture looks like the 1-D one")
        # The volume cut into two blocks (a vtkMultiBlockDataSet sharing the middle plane) draws
        # like the whole: the leaves take the whole dataset's step for the table's opacities and
        # lay the table over the whole's ranges.
        prop.SetTransferFunctionModeTo2D()
        from vtkmodules.vtkImagingCore import vtkExtractVOI
        from vtkmodules.vtkCommonDataModel import vtkMultiBlockDataSet
        mb = vtkMultiBlockDataSet()
        for b, (x0, x1) in enumerate(((0, 15), (15, n - 1))):
            e = vtkExtractVOI()
            e.SetInputData(data)
            e.SetVOI(x0, x1, 0, n - 1, 0, n - 1)
            e.Update()
            mb.SetBlock(b, e.GetOutput())
        ren3, rw3 = make_window(None)
        mm = vtkOctreeVolumeMapper()
        conf(mm)
        vol3 = ovtest.volume_of(data, prop, mm)
        mm.SetInputDataObject(mb)  # the blocks instead of the whole
        ren3.AddVolume(vol3)
        close_view(ren3)
        parts, _ = capture(rw3)
        e = rmse(parts, ours)
        print("2-D transfer function, y = %s: two blocks against the whole RMSE %.2f" % (name, e))
        # (Measured 0.21 / 0.01: the leaves' table spans their ranges' union; each leaf's own
        # range gave 0.56 / 0.72.)
        check(e < 0.5, "%s: two blocks differ from the whole (RMSE %.2f)" % (name, e))
        # Shaded, the leaves render copies grown by a ghost layer (central differences across
        # the shared plane): the copies carry the second array too (before: missing, the
        # gradient taken instead with a warning, RMSE 28.3).
        prop.ShadeOn()
        shaded_messages = ovtest.Messages()
        whole_shaded, *_ = render_case(data, prop, conf, view=close_view)
        parts_shaded, _ = capture(rw3)
        e = rmse(parts_shaded, whole_shaded)
        print("2-D transfer function, y = %s, shaded: two blocks against the whole RMSE %.2f"
              % (name, e))
        check(not shaded_messages.errors and not shaded_messages.warnings,
              "%s shaded: messages %s %s" % (name, shaded_messages.errors,
                                            shaded_messages.warnings))
        check(rmse(whole_shaded, ours) > 1.0, name + ": shading changes nothing")
        check(e < 0.5, "%s shaded: two blocks differ from the whole (RMSE %.2f)" % (name, e))
        prop.ShadeOff()


# Measured against the GPU mapper (Mesa llvmpipe): 3.74 (gradient) and 1.25 (second array).
# The gradient's scale matches: the same table stretched along y by 0.8 or 1.25 gives 7.5-7.8;
# the rest (a little less blue, also at steps of 0.158 like the GPU's) is not explained yet.
TF2D_BOUNDS = {"gradient": 5.0, "second_array": 2.0}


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
    "contexts": case_contexts,
    "nonempty_cells": case_nonempty_cells,
    "voxel_edits": case_voxel_edits,
    "multicomponent": case_multicomponent,
    "blend_modes": case_blend_modes,
    "independent_components": case_independent_components,
    "transfer2d": case_transfer2d,
}

os.makedirs(args.out, exist_ok=True)
CASES[args.case]()
finish()
