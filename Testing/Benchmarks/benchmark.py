"""Time against error: vtkOctreeVolumeMapper and VTK's volume mappers, same run, same machine.

Usage: pvpython benchmark.py --python-dir <build>/lib/paraview-5.11/plugins/OctreeVolume/python
       --bin-dir <build>/Testing/Benchmarks --out <folder> [--quick]
(Testing/Scripts/benchmark.sh builds, runs this under Xvfb and picks the folders.)

Every mapper renders the same scenes into the same VTK window from the same cameras; each image
is compared, in 8-bit units over R, G and B of the framebuffer (black background, so the
premultiplied colour), with an independent float64 reference (ovReferenceRender, built on
Testing/Reference/ovReference.h) cast through the same camera matrix. Writes results.md,
results.json and plots/*.png into --out. Timings are never checked; --quick exits non-zero if a
mapper's image is blank or its error is beyond sanity (RMSE > 20/255), or the reference has not
converged.
"""
import argparse
import atexit
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

p = argparse.ArgumentParser()
p.add_argument("--python-dir", required=True)
p.add_argument("--bin-dir", required=True, help="folder with ovReferenceRender and ovCoreBenchmark")
p.add_argument("--out", required=True)
p.add_argument("--quick", action="store_true", help="small sizes, for CI (about a minute)")
p.add_argument("--only", default="", help="comma-separated scene names (default: all)")
p.add_argument("--skip-large", action="store_true", help="no 512^3 volumes")
p.add_argument("--skip-small", action="store_true", help="no 64^3 volumes (full mode)")
p.add_argument("--small-only", action="store_true", help="only the 64^3 volumes (full mode)")
p.add_argument("--labels", default="", help="only rows whose label contains one of these "
               "comma-separated strings, and no extras (to add rows to an earlier run)")
p.add_argument("--exclude", default="", help="leave out rows whose label contains one of these "
               "comma-separated strings")
p.add_argument("--extras-only", default="", help="no matrix: only these comma-separated "
               "extras (threads, large, kernel, coverage), e.g. large for 512^3 into 1024^2")
p.add_argument("--report", default="", help="write results.md and plots from this results.json "
               "without measuring")
p.add_argument("--views", type=int, default=0, help="compare in only the first N views "
               "(default: all three)")
p.add_argument("--no-convergence", action="store_true", help="skip the reference at half the "
               "step (its convergence check)")
p.add_argument("--ref-cache", default="", help="folder keeping reference images between runs "
               "(keyed by a hash of the scene's data and the reference's whole spec)")
a = p.parse_args()
sys.path.insert(0, a.python_dir)

import numpy as np  # noqa: E402
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkUnsignedCharArray, vtkVersion  # noqa: E402
from vtkmodules.vtkCommonDataModel import vtkImageData, vtkPiecewiseFunction  # noqa: E402
from vtkmodules.vtkRenderingCore import (  # noqa: E402
    vtkColorTransferFunction, vtkRenderer, vtkRenderWindow, vtkVolume, vtkVolumeProperty)
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401
from vtkmodules.vtkRenderingVolume import vtkFixedPointVolumeRayCastMapper  # noqa: E402
from vtkmodules.vtkRenderingVolumeOpenGL2 import (  # noqa: E402
    vtkOpenGLGPUVolumeRayCastMapper, vtkSmartVolumeMapper)

MRI = "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1UCharRaw.nii.gz"
REF = os.path.join(a.bin_dir, "ovReferenceRender")
os.makedirs(os.path.join(a.out, "plots"), exist_ok=True)
tmp = tempfile.mkdtemp(prefix="ovbench-")
atexit.register(shutil.rmtree, tmp, True)  # scene files and references: hundreds of MiB
failures = []


def log(*args):
    print(*args, flush=True)


# ---------------------------------------------------------------------------------------------
# Scenes: values (z, y, x) in numpy, a transfer function as (v, r, g, b, opacity) nodes.

class Scene:
    def __init__(self, name, values=None, nodes=None, rgba=None, spacing=(1, 1, 1), what="",
                 unit=1.0, inside=False):
        self.name, self.values, self.nodes, self.rgba = name, values, nodes, rgba
        self.inside = inside  # cameras inside the box (the near plane cuts it)
        self.ref_step = 1.0  # the reference's substep, relative to the run's
        self.unit = float(unit)  # ScalarOpacityUnitDistance
        self.spacing = tuple(float(s) for s in spacing)
        self.what = what
        arr = values if values is not None else rgba[..., 3]
        self.dims = tuple(int(d) for d in arr.shape[::-1])  # x, y, z

    @property
    def cells(self):
        return self.rgba is not None

    def nonempty(self):
        """Share of voxels a transfer function (or alpha) leaves visible."""
        if self.cells:
            return float(np.mean(self.rgba[..., 3] > 0))
        vs = [n[0] for n in self.nodes if n[4] > 0]
        first = min(vs) if vs else math.inf
        # the last zero-opacity node below the first visible one
        lo = max([n[0] for n in self.nodes if n[4] == 0 and n[0] < first], default=-math.inf)
        return float(np.mean(self.values > lo))


def grid(n):
    z, y, x = np.mgrid[0:n, 0:n, 0:n].astype(np.float32) / np.float32(n - 1)
    return x, y, z


def dense(n):
    x, y, z = grid(n)
    v = 0.5 + 0.5 * np.sin(5.1 * x + 1.3) * np.cos(4.3 * y - 0.7) * np.sin(3.7 * z + 2.1)
    nodes = [(0, 0.1, 0.2, 0.8, 0.002), (0.5, 0.3, 0.9, 0.4, 0.01), (1, 1.0, 0.3, 0.1, 0.05)]
    # the unit distance shrinks with n so that every size looks like 256^3
    return Scene("dense", v.astype(np.float32), nodes, what="smooth field, opacity everywhere",
                 unit=n / 256.0)


def blobs(n):
    x, y, z = grid(n)
    rng = np.random.default_rng(7)
    v = np.zeros_like(x)
    for _ in range(12):
        c = rng.uniform(0.15, 0.85, 3)
        r = 0.06
        v = np.maximum(v, np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) / r ** 2))
    nodes = [(0, 0.1, 0.2, 0.9, 0), (0.5, 0.2, 0.5, 1.0, 0), (0.75, 1.0, 0.8, 0.2, 0.15),
             (1, 1.0, 0.2, 0.1, 0.3)]
    return Scene("blobs", v.astype(np.float32), nodes, what="12 Gaussian blobs", unit=n / 256.0)


def shell(n):
    x, y, z = grid(n)
    r = np.sqrt((x - 0.5) ** 2 + (y - 0.5) ** 2 + (z - 0.5) ** 2)
    w = 0.012
    v = np.exp(-((r - 0.38) / w) ** 2)
    nodes = [(0, 0.1, 0.2, 0.9, 0), (0.3, 0.2, 0.5, 1.0, 0), (0.65, 1.0, 0.8, 0.2, 0.3),
             (1, 1.0, 0.2, 0.1, 0.6)]
    return Scene("shell", v.astype(np.float32), nodes, what="thin spherical shell", unit=n / 256.0)


def voxels(n):
    x, y, z = grid(n)
    h = 0.15 + 0.08 * np.sin(9 * x) * np.cos(7 * z)
    rgba = np.zeros(x.shape + (4,), np.uint8)
    ground = y < h
    rgba[..., 0] = np.where(ground, 60 + 120 * x, 240).astype(np.uint8)
    rgba[..., 1] = np.where(ground, 140 + 80 * z, 240).astype(np.uint8)
    rgba[..., 2] = np.where(ground, 60, 255).astype(np.uint8)
    # empty voxels black, clouds white
    rng = np.random.default_rng(3)
    cloud = np.zeros_like(x)
    for _ in range(6):
        c = rng.uniform(0.2, 0.8, 3)
        c[1] = rng.uniform(0.55, 0.8)
        cloud = np.maximum(cloud, np.exp(-((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2)
                                         / 0.1 ** 2))
    a_cloud = np.where(cloud > 0.5, 1 + 60 * cloud, 0).astype(np.uint8)
    rgba[..., 3] = np.where(ground, 255, a_cloud)
    rgba[..., :3] *= (rgba[..., 3:] > 0)
    return Scene("voxels", None, None, rgba=rgba, what="RGBA cells: opaque terrain, "
                 "translucent clouds", unit=1.0)


def mri():
    if not os.path.exists(MRI):
        return None
    from vtkmodules.vtkIOImage import vtkNIFTIImageReader
    r = vtkNIFTIImageReader()
    r.SetFileName(MRI)
    r.Update()
    img = r.GetOutput()
    d = img.GetDimensions()
    v = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(d[2], d[1], d[0]).astype(np.float32)
    nodes = [(0, 0.0, 0.0, 0.0, 0), (60, 0.6, 0.3, 0.2, 0), (120, 0.9, 0.7, 0.6, 0.04),
             (255, 1.0, 1.0, 0.9, 0.3)]
    return Scene("mri", v, nodes, spacing=img.GetSpacing(),
                 what="T1 MRI, %dx%dx%d uint8 (insighttoolkit5-examples)" % d)


def dense_inside(n):
    """The dense field seen from inside the volume: the near plane cuts the box."""
    sc = dense(n)
    sc.name, sc.inside, sc.what = "dense-inside", True, "dense field, camera inside the volume"
    return sc


def labels(n):
    """A uint8 label volume (tissue classes 0-5 as a segmentation gives them), point data, and a
    transfer function with one opacity step per label (each label's range [l - 1/2, l + 1/2]
    gets its colour and opacity; the steps are 1/100 wide)."""
    x, y, z = grid(n)
    lab = np.zeros(x.shape, np.uint8)
    r = np.sqrt(((x - 0.5) / 0.42) ** 2 + ((y - 0.5) / 0.36) ** 2 + ((z - 0.5) / 0.40) ** 2)
    lab[r < 1.0] = 1                                  # "skin"
    lab[r < 0.93] = 2                                 # "fat"
    lab[(r < 0.80) & (r >= 0.72)] = 3                 # "bone", a shell
    rng = np.random.default_rng(5)
    for label in (4, 4, 5, 5, 5):                     # "organs"
        c = rng.uniform(0.35, 0.65, 3)
        rad = rng.uniform(0.05, 0.12)
        lab[((x - c[0]) ** 2 + (y - c[1]) ** 2 + (z - c[2]) ** 2) < rad ** 2] = label
    colors = {1: (0.9, 0.7, 0.6), 2: (0.9, 0.8, 0.3), 3: (1.0, 1.0, 0.9), 4: (0.8, 0.1, 0.1),
              5: (0.2, 0.3, 0.9)}
    opac = {1: 0.02, 2: 0.005, 3: 0.4, 4: 0.25, 5: 0.15}
    nodes = [(0, 0, 0, 0, 0)]
    for l in range(1, 6):
        cr, cg, cb = colors[l]
        nodes += [(l - 0.5, cr, cg, cb, 0.0), (l - 0.49, cr, cg, cb, opac[l]),
                  (l + 0.49, cr, cg, cb, opac[l]), (l + 0.5, cr, cg, cb, 0.0)]
    sc = Scene("labels", lab, nodes, what="uint8 labels 0-5, one opacity step per label",
               unit=n / 256.0)
    # Label boundaries are steps of the data and of the transfer function at once: the reference
    # needs half the usual substep to converge (measured at 48^3: 0.061 -> 0.021 -> 0.005 RMSE
    # between substeps 1/16, 1/32, 1/64, 1/128).
    sc.ref_step = 0.5
    return sc


# ---------------------------------------------------------------------------------------------
# VTK side: data, property, window, cameras.

def vtk_image(scene, as_points):
    """The scene as vtkImageData: scalars as point data; RGBA as cell data or, for mappers that
    need points, as point data on the cell centres."""
    img = vtkImageData()
    img.SetSpacing(scene.spacing)
    if scene.cells:
        flat = np.ascontiguousarray(scene.rgba.reshape(-1, 4))
        arr = numpy_to_vtk(flat, deep=1)
        arr.SetName("rgba")
        if as_points:
            img.SetDimensions(scene.dims)
            img.SetOrigin([0.5 * s for s in scene.spacing])
            img.GetPointData().SetScalars(arr)
        else:
            img.SetDimensions([d + 1 for d in scene.dims])
            img.GetCellData().SetScalars(arr)
    else:
        img.SetDimensions(scene.dims)
        arr = numpy_to_vtk(np.ascontiguousarray(scene.values.reshape(-1)), deep=1)
        arr.SetName("v")
        img.GetPointData().SetScalars(arr)
    return img


def vtk_property(scene, nearest=False):
    prop = vtkVolumeProperty()
    ctf = vtkColorTransferFunction()
    otf = vtkPiecewiseFunction()
    if scene.cells:
        prop.IndependentComponentsOff()
        otf.AddPoint(0, 0)
        otf.AddPoint(255, 1)
        ctf.AddRGBPoint(0, 0, 0, 0)
        ctf.AddRGBPoint(255, 1, 1, 1)
    else:
        for v, r, g, b, o in scene.nodes:
            ctf.AddRGBPoint(v, r, g, b)
            otf.AddPoint(v, o)
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetScalarOpacityUnitDistance(scene.unit)
    if nearest:
        prop.SetInterpolationTypeToNearest()
    else:
        prop.SetInterpolationTypeToLinear()
    return prop


def views(scene):
    """(name, azimuth, elevation, parallel) of the cameras whose images are compared."""
    if scene.inside:
        return [("inside 30/20", 30, 20, False), ("inside 120/-25", 120, -25, False),
                ("inside 250/10", 250, 10, False)]
    return [("persp 30/20", 30, 20, False), ("persp 120/-25", 120, -25, False),
            ("parallel 30/20", 30, 20, True)]


def bounds(scene):
    """The scene's box in world coordinates (cells: the cells' corners; points: the points)."""
    b = []
    for d, s in zip(scene.dims, scene.spacing):
        b += [0.0, (d if scene.cells else d - 1) * s]
    return b


def set_view(ren, scene, view, extra_azimuth=0.0):
    """The camera of `view`, from the scene's own box, whatever box the mapper's input has."""
    _, az, el, par = view
    b = bounds(scene)
    cam = ren.GetActiveCamera()
    if scene.inside:
        # From a point 30 % of the box off its centre, looking at the centre through a wide lens;
        # VTK's clipping range then puts the near plane just in front of the eye.
        c = [0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5])]
        cam.SetFocalPoint(*c)
        cam.SetPosition(c[0], c[1], c[2] + 0.3 * (b[5] - b[4]))
        cam.SetViewUp(0, 1, 0)
        cam.SetParallelProjection(False)
        cam.SetViewAngle(70)
        cam.Azimuth(az + extra_azimuth)
        cam.Elevation(el)
        cam.OrthogonalizeViewUp()
        ren.ResetCameraClippingRange(b)
        return
    cam.SetPosition(0, 0, 1)
    cam.SetFocalPoint(0, 0, 0)
    cam.SetViewUp(0, 1, 0)
    cam.SetParallelProjection(par)
    cam.SetViewAngle(30)
    ren.ResetCamera(b)
    cam.Azimuth(az + extra_azimuth)
    cam.Elevation(el)
    cam.OrthogonalizeViewUp()
    ren.ResetCamera(b)
    cam.Zoom(1.25)
    ren.ResetCameraClippingRange(b)


def capture(rw):
    w, h = rw.GetSize()
    arr = vtkUnsignedCharArray()
    rw.GetPixelData(0, 0, w - 1, h - 1, 0, arr, 0)
    return vtk_to_numpy(arr).reshape(h, w, 3).astype(np.float64)


_windows = {}


def make_window(size):
    """One window per image size for the whole run (an X connection each; Xvfb runs out of them
    if every row opens its own), emptied of volumes and rendered once."""
    if size not in _windows:
        rw = vtkRenderWindow()
        rw.SetSize(size, size)
        rw.SetOffScreenRendering(1)
        rw.SetMultiSamples(0)
        ren = vtkRenderer()
        ren.SetBackground(0, 0, 0)
        rw.AddRenderer(ren)
        _windows[size] = (ren, rw)
    ren, rw = _windows[size]
    vols = ren.GetVolumes()
    for v in [vols.GetItemAsObject(i) for i in range(vols.GetNumberOfItems())]:
        ren.RemoveVolume(v)
        v.ReleaseGraphicsResources(rw)
    rw.Render()
    return ren, rw


def camera_matrix(ren):
    cam = ren.GetActiveCamera()
    m = cam.GetCompositeProjectionTransformMatrix(ren.GetTiledAspectRatio(), -1, 1)
    return [m.GetElement(i, j) for i in range(4) for j in range(4)]


# ---------------------------------------------------------------------------------------------
# Reference images.

def scene_files(scene):
    key = os.path.join(tmp, "%s_%d" % (scene.name, scene.dims[0]))
    if not os.path.exists(key + ".f64"):
        if scene.cells:
            c = scene.rgba.astype(np.float64) / 255.0
            c.reshape(-1, 4).tofile(key + ".f64")
        else:
            scene.values.astype(np.float64).reshape(-1).tofile(key + ".f64")
    return key + ".f64"


_data_hashes = {}


def reference(scene, matrix, size, step):
    path = scene_files(scene)
    spec = os.path.join(tmp, "spec.txt")
    out = reference_uncached(scene, path, spec, matrix, size, step) if not a.ref_cache else None
    if out is not None:
        return out
    import hashlib
    if path not in _data_hashes:
        h = hashlib.sha1()
        with open(path, "rb") as f:
            for chunk in iter(lambda: f.read(1 << 22), b""):
                h.update(chunk)
        _data_hashes[path] = h.hexdigest()
    write_spec(scene, path, spec, matrix, size, step)
    with open(spec) as f:
        text = f.read().replace(path, _data_hashes[path])
    with open(REF, "rb") as f:  # a changed reference renderer invalidates the cache
        text += hashlib.sha1(f.read()).hexdigest()
    key = hashlib.sha1(text.encode()).hexdigest()
    os.makedirs(a.ref_cache, exist_ok=True)
    cached = os.path.join(a.ref_cache, key + ".f64")
    if not os.path.exists(cached):
        img = reference_uncached(scene, path, spec, matrix, size, step)
        img.tofile(cached + ".tmp")
        os.replace(cached + ".tmp", cached)
    return np.fromfile(cached, dtype=np.float64).reshape(size, size, 4)


def write_spec(scene, path, spec, matrix, size, step):
    with open(spec, "w") as f:
        f.write("dims %d %d %d\n" % scene.dims)
        f.write("spacing %.17g %.17g %.17g\n" % scene.spacing)
        f.write("origin 0 0 0\n")
        f.write("cells %d\n" % (1 if scene.cells else 0))
        f.write("unit %.17g\n" % scene.unit)
        f.write("step %.17g\nsize %d %d\n" % (step, size, size))
        f.write("matrix " + " ".join("%.17g" % v for v in matrix) + "\n")
        f.write(("colors %s\n" if scene.cells else "values %s\n") % path)
        for node in scene.nodes or []:
            f.write("node " + " ".join("%.17g" % v for v in node) + "\n")


def reference_uncached(scene, path, spec, matrix, size, step):
    write_spec(scene, path, spec, matrix, size, step)
    out = os.path.join(tmp, "ref.f64")
    subprocess.run([REF, spec, out], check=True)
    return np.fromfile(out, dtype=np.float64).reshape(size, size, 4)


def errors(img, ref):
    """RMSE and max error, 8-bit units, R, G and B; PSNR in dB."""
    d = img - 255.0 * np.clip(ref[..., :3], 0, 1)
    rmse = math.sqrt(float(np.mean(d * d)))
    psnr = 20 * math.log10(255.0 / rmse) if rmse > 0 else math.inf
    return rmse, float(np.max(np.abs(d))), psnr


def bias(img, ref):
    """Sum and count of the signed error (8-bit units, R, G and B) over the pixels the volume
    covers (reference opacity over 1/255): a uniform darkening shows here, noise averages out."""
    covered = ref[..., 3] > 1 / 255.0
    d = (img - 255.0 * np.clip(ref[..., :3], 0, 1))[covered]
    return float(np.sum(d)), int(d.size)


# ---------------------------------------------------------------------------------------------
# Mappers.

# Mapper settings that restore the kernel's behaviour before issue 13 (where the mapper has them).
OLD_DEFAULTS = {"PreIntegration": 0, "AdaptiveSteps": 0}


def ours(sd, mode="ftb", threads=0, octree=True, et=None, props=None, name=None):
    """Our mapper; props: more settings by name (e.g. {"PreIntegration": 0}), set where the
    mapper has them."""
    props = props or {}

    def make():
        m = vtkOctreeVolumeMapper()
        if et is not None:
            m.SetEarlyTerminationOpacity(et)
        for k, v in props.items():
            if hasattr(m, "Set" + k):
                getattr(m, "Set" + k)(v)
        m.SetSampleDistance(sd)
        m.SetAutoAdjustImageSampleDistance(False)
        m.SetImageSampleDistance(1.0)
        m.SetNumberOfThreads(threads)
        m.SetUseOctree(octree)
        {"ftb": m.SetCompositingModeToFrontToBack, "btf": m.SetCompositingModeToBackToFront,
         "firsthit": m.SetCompositingModeToFirstHit}[mode]()
        return m
    label = "octree " + mode + ("" if octree else " no-octree") + (" %dt" % threads if threads else "")
    label += "" if et is None else " ET %g" % et
    label += "".join(" %s %g" % kv for kv in sorted(props.items()))
    return dict(mapper="octree", label=name or label, sd=sd, make=make, mode=mode, points=False)


def fixed_point(sd):
    def make():
        m = vtkFixedPointVolumeRayCastMapper()
        m.SetSampleDistance(sd)
        m.SetInteractiveSampleDistance(sd)
        m.AutoAdjustSampleDistancesOff()
        m.LockSampleDistanceToInputSpacingOff()
        m.SetImageSampleDistance(1.0)
        return m
    return dict(mapper="fixedpoint", label="fixed point", sd=sd, make=make, mode="ftb", points=True)


def gpu(sd):
    def make():
        m = vtkOpenGLGPUVolumeRayCastMapper()
        m.SetSampleDistance(sd)
        m.AutoAdjustSampleDistancesOff()
        m.LockSampleDistanceToInputSpacingOff()
        return m
    return dict(mapper="gpu", label="GPU (llvmpipe)", sd=sd, make=make, mode="ftb", points=False)


def smart(sd):
    """vtkSmartVolumeMapper as ParaView's "Volume" creates it; sd None keeps its own defaults
    (automatic sample distance, auto-adjust on)."""
    def make():
        m = vtkSmartVolumeMapper()
        m.SetRequestedRenderModeToDefault()
        if sd is not None:
            m.SetSampleDistance(sd)
            m.AutoAdjustSampleDistancesOff()
            m.InteractiveAdjustSampleDistancesOff()
        return m
    return dict(mapper="smart", label="smart" + (" (defaults)" if sd is None else ""), sd=sd,
                make=make, mode="ftb", points=False)


def render_row(scene, spec, size, refs, frames, still_frames, data_cache):
    """First frame, orbit frames, still frames and one image per view for one mapper setting."""
    as_points = spec["points"] and scene.cells
    key = (scene.name, as_points)
    if key not in data_cache:
        data_cache[key] = vtk_image(scene, as_points)
    ren, rw = make_window(size)  # the window and its context exist before the first frame
    m = spec["make"]()
    m.SetInputData(data_cache[key])
    vol = vtkVolume()
    vol.SetMapper(m)
    vol.SetProperty(vtk_property(scene, nearest=scene.cells))  # voxels: no blending of cells
    ren.AddVolume(vol)
    vs = views(scene)
    set_view(ren, scene, vs[0])
    t0 = time.perf_counter()
    rw.Render()
    rw.WaitForCompletion()
    first = 1000 * (time.perf_counter() - t0)
    samples = m.GetLastSamples() if hasattr(m, "GetLastSamples") else None  # ours: samples taken
    images = [capture(rw)]
    orbit = []
    for f in range(frames):
        set_view(ren, scene, vs[0], 7.0 * (f + 1))
        t0 = time.perf_counter()
        rw.Render()
        rw.WaitForCompletion()
        orbit.append(1000 * (time.perf_counter() - t0))
    still = []
    for f in range(still_frames):
        t0 = time.perf_counter()
        rw.Render()
        rw.WaitForCompletion()
        still.append(1000 * (time.perf_counter() - t0))
    for view in vs[1:len(refs)]:
        set_view(ren, scene, view)
        rw.Render()
        images.append(capture(rw))
    row = dict(scene=scene.name, size=list(scene.dims), image=size, mapper=spec["mapper"],
               label=spec["label"], mode=spec["mode"], sd=spec["sd"], first_ms=first,
               median_ms=statistics.median(orbit) if orbit else first,
               min_ms=min(orbit) if orbit else first,
               still_ms=statistics.median(still) if still else None)
    if spec["mapper"] == "smart":
        row["smart_mode"] = m.GetLastUsedRenderMode()
    if samples is not None:
        row["samples"] = int(samples)  # first view: a cost the machine's load leaves alone
    blank = max(float(img.max()) for img in images) < 8
    row["blank"] = blank
    if refs and spec["mode"] != "firsthit":
        sq, worst, n, bsum, bn = 0.0, 0.0, 0, 0.0, 0
        for img, ref in zip(images, refs):
            e, w, _ = errors(img, ref)
            sq += e * e * img.size
            n += img.size
            worst = max(worst, w)
            bs, bc = bias(img, ref)
            bsum, bn = bsum + bs, bn + bc
        row["rmse"] = math.sqrt(sq / n)
        row["bias"] = bsum / bn if bn else 0.0
        row["max"] = worst
        row["psnr"] = 20 * math.log10(255.0 / row["rmse"]) if row["rmse"] > 0 else math.inf
    ren.RemoveVolume(vol)
    vol.ReleaseGraphicsResources(rw)
    return row


def sanity(row):
    where = "%s %s %s sd %s" % (row["scene"], row["size"][0], row["label"], row["sd"])
    if row["blank"]:
        failures.append(where + ": blank image")
    # Beyond sanity: 20/255 for ours; the fixed-point mapper reaches 24 on the label volume, so
    # the peers' bound only catches a broken image.
    limit = 20 if row["mapper"] == "octree" else 60
    if row.get("rmse", 0) > limit:
        failures.append(where + ": RMSE %.2f > %d" % (row["rmse"], limit))


# ---------------------------------------------------------------------------------------------
# Time at equal-or-lower error along a peer's curve.

def peer_time_at(peer_rows, err):
    """The peer's time at error `err`, linearly interpolated along its Pareto front (time falling
    with error); None if the peer never gets that accurate."""
    pts = sorted((r["rmse"], r["median_ms"]) for r in peer_rows if "rmse" in r)
    front = []
    for e, t in pts:
        if not front or t < front[-1][1]:
            front.append((e, t))
    if not front or err < front[0][0]:
        return None
    for (e0, t0), (e1, t1) in zip(front, front[1:]):
        if e0 <= err <= e1:
            return t0 + (t1 - t0) * (err - e0) / (e1 - e0) if e1 > e0 else t1
    return front[-1][1]


def speedups(rows):
    for r in rows:
        if r["mapper"] != "octree" or "rmse" not in r:
            continue
        for peer in ("fixedpoint", "gpu"):
            pr = [q for q in rows if q["mapper"] == peer and q["scene"] == r["scene"]
                  and q["size"] == r["size"] and q["image"] == r["image"]]
            t = peer_time_at(pr, r["rmse"])
            if t is not None:
                r["speedup_" + peer] = t / r["median_ms"]
            elif pr:
                # the peer never reaches our error: its most accurate point, a lower bound
                best = min((q for q in pr if "rmse" in q), key=lambda q: q["rmse"], default=None)
                if best:
                    r["speedup_" + peer] = best["median_ms"] / r["median_ms"]
                    r["speedup_" + peer + "_bound"] = True


# ---------------------------------------------------------------------------------------------
# Plans.

if a.quick:
    configs = [dict(n=48, image=128, frames=1, still=1, views=3, step=1 / 16.0,
                    sds=[1.0, 0.5], extra_modes=True)]
else:
    configs = [dict(n=64, image=256, frames=3, still=2, views=3, step=1 / 32.0,
                    sds=[2.0, 1.0, 0.5, 0.25], extra_modes=False),
               dict(n=256, image=512, frames=4, still=3, views=3, step=1 / 8.0,
                    sds=[2.0, 1.0, 0.5, 0.25], extra_modes=True)]
if a.skip_small and not a.quick:
    configs = configs[-1:]
if a.small_only and not a.quick:
    configs = configs[:1]
only = set(filter(None, a.only.split(",")))
rows, convergence = [], []
t_start = time.perf_counter()
extras = {}
if a.report:
    # Only the report again, from a results.json (for instance after changing its layout).
    with open(a.report) as f:
        saved = json.load(f)
    rows, convergence, extras = saved["rows"], saved["convergence"], saved["extras"]
    configs[-1]["n"] = max(r["size"][0] for r in rows if r["scene"] != "mri")
    configs[-1]["image"] = max(r["image"] for r in rows)

extras_only = set(filter(None, a.extras_only.split(",")))


def want(extra):
    """Whether this run measures the extra `extra` (threads, large, kernel, coverage)."""
    return not a.report and not a.labels and (not extras_only or extra in extras_only)


if not a.report and not extras_only:
    for cfg in configs:
        n, size = cfg["n"], cfg["image"]
        makers = [dense, blobs, shell, voxels, lambda n_: mri(), labels, dense_inside]
        for make in makers:
            scene = make(n)
            if scene is None:
                log("MRI volume not found (%s): apt-get install insighttoolkit5-examples" % MRI)
                continue
            if only and scene.name not in only:
                continue
            if scene.name == "mri" and cfg is not configs[-1]:
                continue  # native size: once
            log("== %s %s (%.2f %% visible), %d^2 image" % (scene.name, "x".join(map(str, scene.dims)),
                                                           100 * scene.nonempty(), size))
            # References, one per view, in the cameras VTK uses (they depend only on the data's
            # bounds, identical for every mapper here).
            ren, rw = make_window(size)
            vol = vtkVolume()
            ren.AddVolume(vol)
            dummy = vtkOpenGLGPUVolumeRayCastMapper()
            dummy.SetInputData(vtk_image(scene, False))
            vol.SetMapper(dummy)
            refs = []
            step = cfg["step"] * min(scene.spacing) * scene.ref_step
            for view in views(scene)[:a.views or cfg["views"]]:
                set_view(ren, scene, view)
                t0 = time.perf_counter()
                refs.append(reference(scene, camera_matrix(ren), size, step))
                log("reference %s: %.1f s" % (view[0], time.perf_counter() - t0))
            # Convergence: the first view again at half the step.
            t0 = time.perf_counter()
            if a.no_convergence:
                half = refs[0]
            else:
                set_view(ren, scene, views(scene)[0])
                half = reference(scene, camera_matrix(ren), size, step / 2)
            d = 255.0 * (half - refs[0])
            conv = dict(scene=scene.name, size=list(scene.dims), image=size, step=step,
                        rmse=math.sqrt(float(np.mean(d * d))), max=float(np.max(np.abs(d))),
                        max_alpha=float(refs[0][..., 3].max()), seconds=time.perf_counter() - t0)
            convergence.append(conv)
            log("reference convergence step %.4g -> %.4g: RMSE %.4f, max %.3f (%.1f s)"
                % (step, step / 2, conv["rmse"], conv["max"], conv["seconds"]))
            if conv["rmse"] >= 0.05:
                failures.append("%s: reference not converged (%.3f)" % (scene.name, conv["rmse"]))
            if conv["max_alpha"] < 0.2:
                failures.append("%s: reference nearly empty" % scene.name)
            del dummy
            specs = [ours(sd) for sd in cfg["sds"]]
            # The settings that were the defaults before issue 13 (point sampling, early
            # termination at 0.99): the speed targets compare against these, in the same run.
            specs += [ours(1.0, et=0.99, props=OLD_DEFAULTS, name="octree ftb old defaults")]
            specs += [ours(sd, et=0.99, props=OLD_DEFAULTS, name="octree ftb old defaults")
                      for sd in cfg["sds"] if sd != 1.0]
            # Point sampling at fixed steps (AdaptiveSteps off: no shortened steps in blocks
            # where the transfer function is steep), the defaults before the shortened steps.
            specs += [ours(sd, props={"AdaptiveSteps": 0}, name="octree ftb fixed steps")
                      for sd in cfg["sds"]]
            # Pre-integration (off by default since it measured slower at equal error on
            # these scenes): what the PreIntegration default is weighed against.
            specs += [ours(sd, props={"PreIntegration": 1}, name="octree ftb pre-integrated")
                      for sd in cfg["sds"]]
            if cfg["extra_modes"]:
                specs += [ours(1.0, "btf"), ours(1.0, "firsthit"), ours(1.0, octree=False),
                          ours(1.0, et=1.0), ours(1.0, et=0.996), ours(0.5, et=0.996),
                          ours(1.0, et=1 - 0.5 / 255)]
            if not (a.quick and scene.name in ("labels", "dense-inside")):  # CI time
                specs += [fixed_point(sd) for sd in cfg["sds"]]
                specs += [gpu(sd) for sd in cfg["sds"]]
                specs += [smart(sd) for sd in cfg["sds"][1:3]] + [smart(None)]
            if a.labels:
                specs = [sp for sp in specs
                         if any(x in sp["label"] for x in a.labels.split(","))]
            if a.exclude:
                specs = [sp for sp in specs
                         if not any(x in sp["label"] for x in a.exclude.split(","))]
            cache = {}
            for spec in specs:
                row = render_row(scene, spec, size, refs, cfg["frames"],
                                 cfg["still"] if spec["sd"] in (1.0, None) else 0, cache)
                sanity(row)
                rows.append(row)
                with open(os.path.join(a.out, "rows-partial.json"), "w") as f:
                    json.dump(rows, f, default=str)  # kept if the run dies later
                log("%-24s sd %-5s first %8.1f ms  median %8.1f ms  RMSE %s%s" % (
                    row["label"], row["sd"], row["first_ms"], row["median_ms"],
                    "%.3f" % row["rmse"] if "rmse" in row else "n/a",
                    "  samples %d" % row["samples"] if "samples" in row else ""))
speedups(rows)
log("matrix done in %.0f s" % (time.perf_counter() - t_start))


# ---------------------------------------------------------------------------------------------
# Extras: thread scaling, large volumes, kernel costs, ray geometry against the GPU mapper.

big = configs[-1]
n_threads = os.cpu_count() or 1
if a.labels:
    extras = dict(threads=[], large=[], kernel="", coverage=[])
if not a.report and not a.labels:
    extras["threads"] = []
    for make in (blobs, dense) if want("threads") else ():
        scene = make(big["n"])
        if only and scene.name not in only:
            continue
        cache = {}
        for t in sorted(set([1, 2, n_threads])):
            if t > n_threads:
                continue
            row = render_row(scene, ours(1.0, threads=t), big["image"], [], big["frames"], 0, cache)
            extras["threads"].append(row)
            log("threads %d %s: median %.1f ms" % (t, scene.name, row["median_ms"]))

    extras["large"] = []
    if not a.quick and not a.skip_large and want("large"):
        for make in (blobs, dense):
            scene = make(512)
            if only and scene.name not in only:
                continue
            cache = {}
            for spec in (ours(1.0), fixed_point(1.0), gpu(1.0)):
                row = render_row(scene, spec, 1024, [], 2, 0, cache)
                sanity(row)
                extras["large"].append(row)
                log("512^3 %s %s: first %.0f ms, median %.0f ms" % (scene.name, spec["label"],
                                                                     row["first_ms"], row["median_ms"]))
            del scene, cache

    # Kernel costs from the kernel benchmark: octree build, TF re-derivation, voxel update, memory.
    kb = [os.path.join(a.bin_dir, "ovCoreBenchmark")] + (
        ["--size", "48", "--image", "64", "--frames", "1"] if a.quick
        else ["--size", "256", "--image", "512", "--frames", "3"])
    extras["kernel"] = subprocess.run(kb, check=True, capture_output=True,
                                      text=True).stdout if want("kernel") else ""
    log(extras["kernel"])


def coverage_check():
    """Pixels covered by an opaque white box: the reference against each mapper, pixel for pixel,
    in a perspective and a parallel view. A pixel is covered if its centre's ray meets the box."""
    nb = 48
    scene = Scene("block", np.ones((nb, nb, nb), np.float32),
                  [(0, 1, 1, 1, 1.0), (1, 1, 1, 1, 1.0)], spacing=(1.0, 0.9, 1.1), unit=1.0)
    out = []
    for view in (views(scene)[0], views(scene)[2]):
        ren, rw = make_window(256)
        vol = vtkVolume()
        dummy = vtkOpenGLGPUVolumeRayCastMapper()
        dummy.SetInputData(vtk_image(scene, False))
        vol.SetMapper(dummy)
        ren.AddVolume(vol)
        set_view(ren, scene, view)
        ref = reference(scene, camera_matrix(ren), 256, 0.05)[..., 3] > 0.5
        for spec in (gpu(0.25), ours(1.0), fixed_point(0.25)):
            ren, rw = make_window(256)
            m = spec["make"]()
            m.SetInputData(vtk_image(scene, False))
            vol = vtkVolume()
            vol.SetMapper(m)
            vol.SetProperty(vtk_property(scene))
            ren.AddVolume(vol)
            set_view(ren, scene, view)
            rw.Render()
            cov = capture(rw).max(axis=2) > 127
            # per row: first and last covered column
            shifts = []
            for y in range(256):
                xr, xm = np.flatnonzero(ref[y]), np.flatnonzero(cov[y])
                if len(xr) and len(xm):
                    shifts += [int(xm[0] - xr[0]), int(xm[-1] - xr[-1])]
                elif len(xr) or len(xm):
                    shifts.append(999)
            out.append(dict(view=view[0], mapper=spec["label"], sd=spec["sd"],
                            ref_pixels=int(ref.sum()), differing=int((ref != cov).sum()),
                            max_edge_shift=max((abs(v) for v in shifts), default=0),
                            mean_edge_shift=float(np.mean(shifts)) if shifts else 0.0))
            log("coverage %s %s: %d of %d pixels differ, edge shift max %d px, mean %.3f px"
                % (view[0], spec["label"], out[-1]["differing"], out[-1]["ref_pixels"],
                   out[-1]["max_edge_shift"], out[-1]["mean_edge_shift"]))
    return out


if not a.report and not a.labels:
    extras["coverage"] = coverage_check() if want("coverage") else []
speedups(rows)


# ---------------------------------------------------------------------------------------------
# Output.

def machine():
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    ren, rw = make_window(16)
    gl = "unknown"
    caps = rw.ReportCapabilities() or ""
    for line in caps.splitlines():
        if "renderer string" in line:
            gl = line.split(":", 1)[1].strip()
    mem = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2.0 ** 30
    return dict(cpu=cpu, cores=n_threads, memory_gib=round(mem, 1), os=platform.platform(),
                gl=gl, vtk=vtkVersion.GetVTKVersion(), quick=a.quick,
                date=time.strftime("%Y-%m-%d %H:%M UTC", time.gmtime()))


def fmt(v, f="%.1f"):
    return "—" if v is None else (f % v)


def speed(r, peer):
    v = r.get("speedup_" + peer)
    if v is None:
        return "—"
    return ("≥%.1f×" if r.get("speedup_" + peer + "_bound") else "%.1f×") % v


def row_line(r):
    return "| %s | %s | %d² | %s | %s | %.0f | %.1f | %.1f | %s | %s | %s | %s | %s | %s | %s |" % (
        r["scene"], "×".join(map(str, r["size"])), r["image"], r["label"],
        "auto" if r["sd"] is None else "%g" % r["sd"], r["first_ms"], r["median_ms"],
        r.get("min_ms", r["median_ms"]),
        fmt(r.get("still_ms")), fmt(r.get("rmse"), "%.3f"), fmt(r.get("bias"), "%+.3f"),
        fmt(r.get("max"), "%.1f"), fmt(r.get("psnr"), "%.1f"), speed(r, "fixedpoint"),
        speed(r, "gpu"))


def find(scene, n, mapper, sd, mode="ftb", label=None):
    for r in rows:
        if (r["scene"] == scene and r["size"][0] == n and r["mapper"] == mapper and r["sd"] == sd
                and r["mode"] == mode and (label is None or r["label"] == label)):
            return r
    return None


def targets():
    n = big["n"]
    out = []

    def sp(scene, peer):
        r = find(scene, n, "octree", 1.0, label="octree ftb")
        if r is None or ("speedup_" + peer) not in r:
            return None, ""
        return r["speedup_" + peer], ("≥" if r.get("speedup_" + peer + "_bound") else "")

    for scene, peer, goal in (("blobs", "fixedpoint", 20), ("blobs", "gpu", 20),
                              ("dense", "fixedpoint", 3), ("dense", "gpu", 1.5)):
        v, b = sp(scene, peer)
        # the best of our settings (any sample distance, mode or early termination)
        ours_rows = [r for r in rows if r["mapper"] == "octree" and r["scene"] == scene
                     and r["size"][0] == n and ("speedup_" + peer) in r]
        best = max(ours_rows, key=lambda r: r["speedup_" + peer], default=None)
        best_text = "" if best is None else "; best: %s%.2f× (%s, sd %g, RMSE %.3f)" % (
            "≥" if best.get("speedup_" + peer + "_bound") else "", best["speedup_" + peer],
            best["label"], best["sd"], best["rmse"])
        out.append(("%s %d³ at %d² vs %s, equal-or-lower error" % (scene, n, big["image"], peer),
                    "≥ %g×" % goal,
                    ("—" if v is None else "default: %s%.2f×" % (b, v)) + best_text,
                    "—" if v is None else ("met" if v >= goal else "missed by %.1f×" % (goal / v))
                    + (" (peer never as accurate: a lower bound)" if b else "")))
    for label, pick in (("%d³ (and the MRI)" % n, lambda r: r["size"][0] == n or r["scene"] == "mri"),
                        ("small sizes", lambda r: r["size"][0] != n and r["scene"] != "mri")):
        d = [r for r in rows if r["label"] == "octree ftb" and r["sd"] == 1.0 and "rmse" in r
             and pick(r)]
        if d:
            worst = max(d, key=lambda r: r["rmse"])
            out.append(("default settings RMSE, every scene, %s" % label, "≤ 0.5",
                        ", ".join("%s %.2f" % (r["scene"], r["rmse"]) for r in d),
                        "met" if worst["rmse"] <= 0.5 else "missed (worst: %s %.2f)"
                        % (worst["scene"], worst["rmse"])))
    # Issue 13: accuracy at default settings, and the time-error front against the old defaults.
    dflt = {(r["scene"], r["size"][0]): r for r in rows
            if r["label"] == "octree ftb" and r["sd"] == 1.0 and "rmse" in r}
    big256 = [r for (sc, sz), r in dflt.items()
              if sc in ("dense", "blobs", "shell", "voxels", "mri") and (sz == n or sc == "mri")]
    if big256:
        worst = max(big256, key=lambda r: r["rmse"])
        out.append(("default settings RMSE, %d³ scenes and the MRI" % n, "≤ 0.3",
                    ", ".join("%s %.3f" % (r["scene"], r["rmse"]) for r in big256),
                    "met" if worst["rmse"] <= 0.3 else "missed (worst: %s %.3f)"
                    % (worst["scene"], worst["rmse"])))
    for (sc, sz), r in sorted(dflt.items()):
        if sc == "shell" and sz != n:
            out.append(("default settings RMSE, shell %d³" % sz, "≤ 1", "%.3f" % r["rmse"],
                        "met" if r["rmse"] <= 1 else "missed"))
        if sc == "dense-inside":
            out.append(("default settings RMSE, camera inside the volume (dense %d³)" % sz,
                        "≤ 0.5", "%.3f (bias %+.3f)" % (r["rmse"], r.get("bias", 0)),
                        "met" if r["rmse"] <= 0.5 else "missed"))
        if sc == "labels":
            out.append(("default settings RMSE, uint8 labels %d³" % sz, "—",
                        "%.3f (bias %+.3f)" % (r["rmse"], r.get("bias", 0)), ""))
    for (sc, sz), r in sorted(dflt.items()):
        old = find(sc, sz, "octree", 1.0, label="octree ftb old defaults")
        new = [q for q in rows if q["label"] == "octree ftb" and q["scene"] == sc
               and q["size"][0] == sz and "rmse" in q]
        if old is None or "rmse" not in old or not new:
            continue
        t = peer_time_at(new, old["rmse"])
        if t is None:
            out.append(("%s %d³: new defaults' front at the old defaults' error (%.3f)" % (
                sc, sz, old["rmse"]), "≥ 1.5× faster", "never that inaccurate: —", ""))
            continue
        v = old["median_ms"] / t
        out.append(("%s %d³: new defaults' front at the old defaults' error (%.3f)" % (
            sc, sz, old["rmse"]), "≥ 1.5× faster", "%.2f× (old %.0f ms, new %.0f ms)" % (
            v, old["median_ms"], t), "met" if v >= 1.5 else "missed"))
    vox = [r for r in rows if r["scene"] == "voxels" and r["label"] == "octree ftb ET 1"
           and "rmse" in r and r["size"][0] == n]
    if vox:
        w = max(vox, key=lambda r: r["max"])
        out.append(("per-cell (RGBA voxels) exact to 8-bit rounding (early termination off)",
                    "max ≤ 1, RMSE ≤ 0.3",
                    "RMSE %.3f, max %.2f" % (w["rmse"], w["max"]),
                    "met" if w["max"] <= 1 and w["rmse"] <= 0.3 else "missed"))
    for scene in ("blobs", "dense"):
        t = {r["label"]: r["median_ms"] for r in extras["threads"] if r["scene"] == scene}
        if "octree ftb 1t" in t and "octree ftb 2t" in t:
            v = t["octree ftb 1t"] / t["octree ftb 2t"]
            out.append(("2-thread scaling, %s" % scene, "≥ 1.9×", "%.2f×" % v,
                        "met" if v >= 1.9 else "missed by %.2f" % (1.9 - v)))
    return out


def plots():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    files = []
    series = [("octree (ours, front to back, defaults)", "tab:red", "o",
               lambda r: r["label"] == "octree ftb"),
              ("octree, pre-integrated with adaptive steps", "tab:pink", "P",
               lambda r: r["label"] == "octree ftb pre-integrated"),
              ("octree, old defaults (point sampled, early termination 0.99)", "tab:orange", "D",
               lambda r: r["label"] == "octree ftb old defaults"),
              ("vtkFixedPointVolumeRayCastMapper", "tab:blue", "s",
               lambda r: r["label"] == "fixed point"),
              ("vtkOpenGLGPUVolumeRayCastMapper (llvmpipe)", "tab:green", "^",
               lambda r: r["label"] == "GPU (llvmpipe)"),
              ("vtkSmartVolumeMapper", "tab:purple", "v", lambda r: r["mapper"] == "smart")]
    keys = sorted({(r["scene"], tuple(r["size"]), r["image"]) for r in rows},
                  key=lambda k: (k[1][0], k[0]))
    for scene, size, image in keys:
        fig, ax = plt.subplots(figsize=(6, 4.2))
        for label, color, marker, pick in series:
            pts = sorted(((r["rmse"], r["median_ms"], r["sd"]) for r in rows
                          if r["scene"] == scene and tuple(r["size"]) == size
                          and r["image"] == image and "rmse" in r and pick(r)),
                         key=lambda q: -1 if q[2] is None else q[2])
            if not pts:
                continue
            ax.plot([q[0] for q in pts], [q[1] for q in pts], marker=marker, color=color,
                    label=label)
            for e, t, sd in pts:
                ax.annotate("auto" if sd is None else "%g" % sd, (e, t), fontsize=7,
                            textcoords="offset points", xytext=(3, 3))
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("RMSE against the float64 reference (8-bit units)")
        ax.set_ylabel("median frame time, ms (orbiting)")
        ax.set_title("%s %s, %d² image (labels: sample distance)" % (scene, "×".join(map(str, size)),
                                                                     image), fontsize=10)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        name = "%s_%d_%d.png" % (scene, size[0], image)
        fig.savefig(os.path.join(a.out, "plots", name), dpi=110)
        plt.close(fig)
        files.append(name)
    return files


info = saved["machine"] if a.report else machine()
if not a.report:
    info["seconds"] = time.perf_counter() - t_start
plot_files = plots()
results = dict(machine=info, rows=rows, convergence=convergence, extras=extras,
               targets=targets(), failures=failures)
with open(os.path.join(a.out, "results.json"), "w") as f:
    json.dump(results, f, indent=1, default=str)

md = []
md.append("# OctreeVolume benchmark%s\n" % (" (quick mode)" if a.quick else ""))
md.append("%s; %d cores, %.0f GiB; %s; OpenGL: %s; VTK %s. Ran in %.0f s.\n"
          % (info["date"], info["cores"], info["memory_gib"], info["cpu"], info["gl"],
             info["vtk"], info.get("seconds", 0)))
if info.get("note"):
    md.append(info["note"] + ".\n")
md.append("Error: RGB of the 8-bit framebuffer (black background) against the float64 reference, "
          "pooled over %d views (perspective 30°/20°, perspective 120°/−25°, parallel 30°/20°). "
          "Times: first frame (octree build, texture upload, min/max tables) after the window "
          "exists; median of frames orbiting 7° each (nothing cached); still: median of "
          "re-renders of an unchanged frame. Speed-up: the peer's time at our error, "
          "interpolated along its time–error front (≥: the peer never gets as accurate; its "
          "most accurate point). Sample distances in voxels (all spacings here are 1 except the "
          "MRI's).\n" % big["views"])
md.append("## Targets\n")
md.append("| target | goal | measured | |\n|---|---|---|---|")
for t in results["targets"]:
    md.append("| %s | %s | %s | %s |" % t)
md.append("\n## Time against error\n")
md.append("| scene | size | image | mapper | sample distance | first ms | median ms | min ms "
          "| still ms | RMSE | bias | max | PSNR dB | × fixed point | × GPU |")
md.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    md.append(row_line(r))
md.append("\n## Reference convergence (halving the reference's step)\n")
md.append("| scene | size | image | step | RMSE | max | seconds |\n|---|---|---|---|---|---|---|")
for c in convergence:
    md.append("| %s | %s | %d² | %.4g → %.4g | %.4f | %.3f | %.1f |" % (
        c["scene"], "×".join(map(str, c["size"])), c["image"], c["step"], c["step"] / 2,
        c["rmse"], c["max"], c["seconds"]))
md.append("\n## Ray geometry: coverage of an opaque box, pixel for pixel against the reference\n")
md.append("| view | mapper | covered pixels (reference) | pixels that differ | max edge shift px "
          "| mean edge shift px |\n|---|---|---|---|---|---|")
for c in extras["coverage"]:
    md.append("| %s | %s sd %g | %d | %d | %d | %.3f |" % (
        c["view"], c["mapper"], c["sd"], c["ref_pixels"], c["differing"], c["max_edge_shift"],
        c["mean_edge_shift"]))
md.append("\n## Thread scaling (ours, sample distance 1)\n")
md.append("| scene | size | threads | median ms | speed-up |\n|---|---|---|---|---|")
for r in extras["threads"]:
    base = next(q["median_ms"] for q in extras["threads"] if q["scene"] == r["scene"])
    md.append("| %s | %s | %s | %.1f | %.2f× |" % (r["scene"], "×".join(map(str, r["size"])),
                                                   r["label"].split()[-1], r["median_ms"],
                                                   base / r["median_ms"]))
if extras["large"]:
    md.append("\n## Large volumes (speed only; no reference at this size)\n")
    md.append("| scene | size | image | mapper | sample distance | first ms | median ms |\n"
              "|---|---|---|---|---|---|---|")
    for r in extras["large"]:
        md.append("| %s | %s | %d² | %s | %g | %.0f | %.0f |" % (
            r["scene"], "×".join(map(str, r["size"])), r["image"], r["label"], r["sd"],
            r["first_ms"], r["median_ms"]))
md.append("\n## Kernel costs (ovCoreBenchmark, same run)\n")
md.append(extras["kernel"])
md.append("\n## Plots\n")
for name in plot_files:
    md.append("![%s](plots/%s)" % (name, name))
if failures:
    md.append("\n## Failures\n")
    md += ["- " + f for f in failures]
with open(os.path.join(a.out, "results.md"), "w") as f:
    f.write("\n".join(md) + "\n")
log("wrote %s (%.0f s)" % (os.path.join(a.out, "results.md"), time.perf_counter() - t_start))
if failures:
    log("FAILED:\n  " + "\n  ".join(failures))
    sys.exit(1)
