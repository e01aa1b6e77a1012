"""The README's first command: a real volume in pvbatch, as "Octree Volume" and as ParaView's
own "Volume", side by side, with the time each takes.

Usage (demo.sh runs it under Xvfb):
  pvbatch demo.py --plugin OctreeVolume.so [--file PATH] [--array NAME] [--out DIR]
                  [--size W H] [--frames N]

--file: any file ParaView opens (.vti, .mha, .vtk, ...), and NIfTI (.nii, .nii.gz), which
Debian's ParaView has no reader for (read here with VTK's vtkNIFTIImageReader). Default: the T1
MRI KmeansTest_T1UCharRaw.nii.gz of Debian's insighttoolkit5-examples.
--array: the point (or cell) array to render; default: the first point array, else the first
cell array.

Writes DIR/octree-volume.png and DIR/paraview-volume.png and prints, for both
representations, the time to the first frame (from Show to the first image: data to the
mapper, octree or textures, first cast) and the median still frame (the camera turned by 3
degrees before each, so every frame is cast anew).
"""
import argparse
import os
import statistics
import sys
import time

DEFAULT_FILE = "/usr/share/doc/insighttoolkit5-examples/examples/Data/KmeansTest_T1UCharRaw.nii.gz"

parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
parser.add_argument("--plugin", required=True, help="path of OctreeVolume.so")
parser.add_argument("--file", default=DEFAULT_FILE)
parser.add_argument("--array", default=None)
parser.add_argument("--out", default=".")
parser.add_argument("--size", type=int, nargs=2, default=[800, 600], metavar=("W", "H"))
parser.add_argument("--frames", type=int, default=5, help="still frames to time (median)")
parser.add_argument("--check", action="store_true",
                    help="fail unless both images show the volume and agree (CTest's TestDemo)")
args = parser.parse_args()

from paraview.simple import (  # noqa: E402
    ColorBy,
    CreateRenderView,
    GetColorTransferFunction,
    GetOpacityTransferFunction,
    LoadPlugin,
    OpenDataFile,
    Render,
    SaveScreenshot,
    Show,
    TrivialProducer,
)

if not os.path.exists(args.file):
    sys.exit("demo: %s not found%s" % (args.file, " (Debian package insighttoolkit5-examples)"
                                        if args.file == DEFAULT_FILE else ""))
LoadPlugin(args.plugin, remote=False, ns=globals())
os.makedirs(args.out, exist_ok=True)


def open_volume(path):
    """A source proxy for `path`: ParaView's own reader, or VTK's NIfTI reader."""
    if path.endswith((".nii", ".nii.gz")):
        from vtkmodules.vtkIOImage import vtkNIFTIImageReader
        reader = vtkNIFTIImageReader()
        reader.SetFileName(path)
        reader.Update()
        source = TrivialProducer()
        source.GetClientSideObject().SetOutput(reader.GetOutput())
        return source
    source = OpenDataFile(path)
    if source is None:
        sys.exit("demo: ParaView has no reader for %s" % path)
    return source


def pick_array(source, wanted):
    """(association, name) of the array to render."""
    info = source.GetDataInformation().DataInformation
    for assoc, arrays in (("POINTS", source.PointData), ("CELLS", source.CellData)):
        names = list(arrays.keys())
        if wanted is not None:
            if wanted in names:
                return assoc, wanted
            continue
        if names:
            return assoc, names[0]
    if wanted is not None:
        sys.exit("demo: no point or cell array named %r (has: %s)" % (
            wanted, ", ".join(list(source.PointData.keys()) + list(source.CellData.keys()))))
    sys.exit("demo: %s holds no array to render (%s)" % (args.file, info.GetDataSetTypeAsString()))


t_read = time.perf_counter()
source = open_volume(args.file)
source.UpdatePipeline()
t_read = time.perf_counter() - t_read
association, array = pick_array(source, args.array)
info = source.GetDataInformation()
arrays = source.PointData if association == "POINTS" else source.CellData
lo, hi = arrays[array].GetRange(-1 if arrays[array].GetNumberOfComponents() > 1 else 0)
print("demo: %s, %s, extent %s, array %s %s, range [%g, %g], read in %.2f s" % (
    os.path.basename(args.file), info.GetDataSetTypeAsString(), list(info.GetExtent()),
    association.lower()[:-1], array, lo, hi, t_read))

# One colour and opacity map for both representations (ParaView shares them per array).
lut = GetColorTransferFunction(array)
otf = GetOpacityTransferFunction(array)
if args.file == DEFAULT_FILE:
    # T1 MRI, uint8: air and noise transparent, soft tissue faint and warm, bright tissue pale.
    lut.RGBPoints = [0, 0, 0, 0, 60, 0.6, 0.3, 0.2, 120, 0.9, 0.7, 0.6, 255, 1.0, 1.0, 0.9]
    otf.Points = [0, 0, 0.5, 0, 60, 0, 0.5, 0, 120, 0.04, 0.5, 0, 255, 0.3, 0.5, 0]
else:
    # Anything else: a perceptual colour map over the range, the lowest fifth transparent.
    lut.ApplyPreset("Inferno (matplotlib)", True)
    lut.RescaleTransferFunction(lo, hi)
    span = hi - lo
    otf.Points = [lo, 0, 0.5, 0, lo + 0.2 * span, 0, 0.5, 0, hi, 0.5, 0.5, 0]


def new_view():
    v = CreateRenderView()
    v.ViewSize = list(args.size)
    v.OrientationAxesVisibility = 0
    v.Background = [0.1, 0.1, 0.15]
    try:
        v.UseColorPaletteForBackground = 0
    except AttributeError:
        pass
    return v


def place_camera(v):
    v.ResetCamera()
    cam = v.GetActiveCamera()
    cam.Elevation(-70)  # the MRI's axial slices face the camera at first: look from the front
    cam.Azimuth(35)
    cam.OrthogonalizeViewUp()
    v.ResetCamera()
    cam.Dolly(1.3)


def measure(representation, png):
    v = new_view()
    Render(v)  # the empty view's own first frame (window, context) is not the volume's
    t0 = time.perf_counter()
    d = Show(source, v)
    d.SetRepresentationType(representation)
    ColorBy(d, (association, array))
    d.LookupTable = lut
    d.ScalarOpacityFunction = otf
    place_camera(v)
    Render(v)
    first = time.perf_counter() - t0
    SaveScreenshot(png, v)
    cam = v.GetActiveCamera()
    still = []
    for _ in range(max(args.frames, 1)):
        cam.Azimuth(3)
        t0 = time.perf_counter()
        Render(v)
        still.append(time.perf_counter() - t0)
    return first, statistics.median(still)


rows = []
for representation, name in (("Octree Volume", "octree-volume.png"),
                              ("Volume", "paraview-volume.png")):
    png = os.path.join(args.out, name)
    first, still = measure(representation, png)
    rows.append((representation, first, still, png))

print()
print("%-15s %18s %18s   %s" % ("representation", "first frame (ms)", "still frame (ms)", "image"))
for representation, first, still, png in rows:
    print("%-15s %18.0f %18.0f   %s" % ('"%s"' % representation, 1e3 * first, 1e3 * still, png))
print()
print('"Octree Volume" vs "Volume": first frame %.1fx, still frame %.1fx faster '
      "(%dx%d, median of %d still frames)" % (rows[1][1] / rows[0][1], rows[1][2] / rows[0][2],
                                              args.size[0], args.size[1], max(args.frames, 1)))


if args.check:
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader

    def pixels(path):
        r = vtkPNGReader()
        r.SetFileName(path)
        r.Update()
        d = r.GetOutput().GetDimensions()
        return vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(
            d[1], d[0], -1)[:, :, :3].astype(float)

    ours, theirs = pixels(rows[0][3]), pixels(rows[1][3])
    background = np.array([0.1, 0.1, 0.15]) * 255
    failed = []
    for name, img in (("Octree Volume", ours), ("Volume", theirs)):
        share = float(np.mean(np.abs(img - background).max(axis=2) > 8))
        print("check: %s covers %.1f %% of the image" % (name, 100 * share))
        if share < 0.05:
            failed.append("%s image is (nearly) blank" % name)
    rmse = float(np.sqrt(np.mean((ours - theirs) ** 2)))
    print("check: RMSE between the two images %.2f/255" % rmse)
    # The two differ by the peers' own sampling error (the GPU mapper's is ~1/255 here).
    if rmse > 6:
        failed.append("the two representations disagree: RMSE %.2f/255" % rmse)
    if not all(f > 0 and s > 0 for _, f, s, _ in rows):
        failed.append("a time is missing")
    if failed:
        sys.exit("demo: " + "; ".join(failed))
    print("check: ok")
