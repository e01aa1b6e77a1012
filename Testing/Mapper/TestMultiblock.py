"""vtkOctreeVolumeMapper with composite input whose leaves are image data (run by pvpython under
Xvfb): each leaf gets its own octree, the leaves' images are composited per pixel in visibility
order, and a volume split into blocks renders like the unsplit one.

Usage: pvpython TestMultiblock.py --case NAME --python-dir DIR --out DIR
"""
import argparse
import os
import sys

parser = argparse.ArgumentParser()
parser.add_argument("--case", required=True)
parser.add_argument("--python-dir", required=True)
parser.add_argument("--out", required=True)
args = parser.parse_args()
sys.path.insert(0, args.python_dir)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))

import numpy as np  # noqa: E402
import ovtest  # noqa: E402
from ovtest import (blobs, capture, check, finish, image_from, rmse, save_png,  # noqa: E402
                    scalar_property, standard_view, visible, wavelet)
from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper  # noqa: E402
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkCommonCore import vtkFloatArray  # noqa: E402
from vtkmodules.vtkCommonDataModel import (  # noqa: E402
    vtkImageData, vtkMultiBlockDataSet, vtkPartitionedDataSet, vtkPartitionedDataSetCollection)
from vtkmodules.vtkFiltersSources import vtkSphereSource  # noqa: E402
from vtkmodules.vtkImagingCore import vtkExtractVOI  # noqa: E402
from vtkmodules.vtkRenderingCore import vtkVolume  # noqa: E402
import vtkmodules.vtkRenderingOpenGL2  # noqa: E402,F401

SIZE = 256


def sub_image(data, extent):
    """The part of `data` inside the point extent (its own copy, same origin and spacing)."""
    voi = vtkExtractVOI()
    voi.SetInputData(data)
    voi.SetVOI(*extent)
    voi.Update()
    out = vtkImageData()
    out.DeepCopy(voi.GetOutput())
    return out


def split_2x2x1(data):
    """Four blocks of `data` cut at the middle of x and y, neighbours sharing a point layer (as a
    .vtm of blocks cut from one grid has them)."""
    e = data.GetExtent()
    mx, my = (e[0] + e[1]) // 2, (e[2] + e[3]) // 2
    return [sub_image(data, (x0, x1, y0, y1, e[4], e[5]))
            for (y0, y1) in ((e[2], my), (my, e[3])) for (x0, x1) in ((e[0], mx), (mx, e[1]))]


def multiblock(leaves):
    mb = vtkMultiBlockDataSet()
    for i, leaf in enumerate(leaves):
        mb.SetBlock(i, leaf)
    return mb


def render(data, prop, camera=None, configure=None):
    """(RGB array, window-to-image filter, mapper, renderer, window) of `data` drawn by a new
    mapper in a new window; the standard view unless `camera` is given."""
    ren, rw = ovtest.render_window(SIZE)
    m = vtkOctreeVolumeMapper()
    if configure:
        configure(m)
    m.SetInputDataObject(0, data)  # vtkVolumeMapper's SetInputData takes data sets only
    vol = vtkVolume()
    vol.SetMapper(m)
    vol.SetProperty(prop)
    ren.AddVolume(vol)
    if camera is None:
        standard_view(ren)
    else:
        ren.SetActiveCamera(camera)
    arr, w2i = capture(rw)
    return arr.copy(), w2i, m, ren, rw


def depth_of(rw):
    zb = vtkFloatArray()
    rw.GetZbufferData(0, 0, SIZE - 1, SIZE - 1, zb)
    return vtk_to_numpy(zb).copy()


def save(name, w2i):
    save_png(w2i, os.path.join(args.out, name + ".png"))


def compare(label, arr, ref, max_rmse, max_diff, max_off4=1.0):
    diff = np.abs(arr.astype(int) - ref.astype(int))
    e = rmse(arr, ref)
    d = int(diff.max())
    off4 = float(np.mean(diff.max(axis=2) > 4))
    print("%s: RMSE %.3f/255, max difference %d/255, pixels off by >4: %.3f%%"
          % (label, e, d, 100 * off4))
    check(e <= max_rmse and d <= max_diff and off4 <= max_off4,
          "%s: differs from the unsplit volume (RMSE %.3f > %.2f, max %d > %d or %.4f of the "
          "pixels off by >4 > %.4f)" % (label, e, max_rmse, d, max_diff, off4, max_off4))


# Bounds for a point-data volume split into blocks sharing a face, against the unsplit one. The
# only differences: the step across a shared face is taken as two partial steps (each with its
# own sample and opacity correction; shaded, with ghost layers, whole by one leaf), front-to-back
# termination per leaf, and rounding.
SPLIT_RMSE, SPLIT_MAX = 0.25, 4


def case_split():
    data = wavelet()
    leaves = split_2x2x1(data)
    mb = multiblock(leaves)
    for mode, name in ((0, "front_to_back"), (1, "back_to_front"), (2, "first_hit")):
        for shade in (False, True):
            prop = scalar_property(37, 277, opacity=0.3, shade=shade)
            tag = name + ("_shaded" if shade else "")

            def conf(m, mode=mode):
                m.SetCompositingMode(mode)
                m.SetFirstHitOpacityThreshold(0.1)
            ref, w2i, m0, ren0, rw0 = render(data, prop, configure=conf)
            arr, w2i_mb, m, ren, rw = render(mb, prop, ren0.GetActiveCamera(), conf)
            save("multiblock_split_" + tag, w2i_mb)
            if not shade:
                save("multiblock_unsplit_" + tag, w2i)
            check(visible(ref) > 0.2, tag + ": unsplit volume not visible")
            check(m.GetLastNumberOfLeaves() == 4, "%s: %d leaves rendered, 4 expected"
                  % (tag, m.GetLastNumberOfLeaves()))
            check(m.GetNumberOfOctreeBuilds() == 4, "%s: %d octree builds, one per leaf expected"
                  % (tag, m.GetNumberOfOctreeBuilds()))
            check(np.allclose(m.GetBounds(), m0.GetBounds()), "%s: bounds %s, unsplit %s"
                  % (tag, m.GetBounds(), m0.GetBounds()))
            # Shaded: the leaves get ghost layers from their neighbours, so the gradients at the
            # shared faces are the uncut volume's (without them: First Hit 0.60/255 RMSE, up to
            # 23/255 on the faces).
            compare(tag, arr, ref, SPLIT_RMSE, SPLIT_MAX, 0.0)
            if mode == 2:
                dz = np.abs(depth_of(rw) - depth_of(rw0)).max()
                print("%s: max depth difference %.2e" % (tag, dz))
                check(dz < 1e-4, "%s: first-hit depth differs by %.2e" % (tag, dz))
            # The same leaves as a partitioned dataset, and in a collection: the same picture.
            if mode == 0 and not shade:
                pds = vtkPartitionedDataSet()
                for i, leaf in enumerate(leaves):
                    pds.SetPartition(i, leaf)
                pdc = vtkPartitionedDataSetCollection()
                pdc.SetPartitionedDataSet(0, pds)
                for kind, composite in (("partitioned", pds), ("collection", pdc)):
                    other = render(composite, prop, ren0.GetActiveCamera(), conf)[0]
                    check(np.array_equal(other, arr), "%s input draws another picture than the "
                          "multiblock (RMSE %.3f)" % (kind, rmse(other, arr)))
    # The multiblock path must be able to fail: one block left out is far from the whole.
    prop = scalar_property(37, 277, opacity=0.3)
    ref, _, _, ren0, _ = render(data, prop)
    three = render(multiblock(leaves[:3]), prop, ren0.GetActiveCamera())[0]
    check(rmse(three, ref) > 5 * SPLIT_RMSE, "a missing block goes unnoticed (RMSE %.3f)"
          % rmse(three, ref))


def case_gap_empty_nonimage():
    # Cell data (integrated exactly per voxel): two blocks 3 cells apart render like the whole
    # volume with those cells transparent. An empty image and a polydata leaf ride along.
    n = 32
    v = blobs(n)
    full = (v * 4000).astype(np.uint16)
    gapped = full.copy()
    gapped[:, :, 14:17] = 0
    prop = scalar_property(0, 4000, 0.5)
    ref, _, _, ren0, _ = render(image_from(gapped, cells=True), prop)
    whole = image_from(full, cells=True)
    left = sub_image(whole, (0, 14, 0, n, 0, n))
    right = sub_image(whole, (17, n, 0, n, 0, n))
    nested = vtkMultiBlockDataSet()
    nested.SetBlock(0, right)
    nested.SetBlock(1, vtkImageData())  # empty: skipped silently
    sphere = vtkSphereSource()
    sphere.Update()
    mb = vtkMultiBlockDataSet()
    mb.SetBlock(0, left)
    mb.SetBlock(1, nested)
    mb.SetBlock(2, sphere.GetOutput())  # not image data: one warning, the rest drawn
    mb.SetBlock(3, None)
    messages = ovtest.Messages()
    arr, w2i, m, ren, rw = render(mb, prop, ren0.GetActiveCamera())
    save("multiblock_gap", w2i)
    check(visible(ref) > 0.05, "gap: reference not visible")
    check(m.GetLastNumberOfLeaves() == 2, "gap: %d leaves, 2 expected" % m.GetLastNumberOfLeaves())
    compare("gap (cell data)", arr, ref, 0.05, 1)
    rw.Render()
    ren.GetActiveCamera().Azimuth(10)
    rw.Render()
    warned = [w for w in messages.warnings if "vtkPolyData" in w]
    check(len(warned) == 1, "non-image leaf: %d warnings naming vtkPolyData, 1 expected: %s"
          % (len(warned), messages.warnings))
    check(not messages.errors, "gap: errors logged: %s" % messages.errors)
    # Only empty leaves: nothing drawn, nothing said.
    messages.clear()
    empty = multiblock([vtkImageData(), vtkImageData()])
    arr, _, m, _, _ = render(empty, prop, ren0.GetActiveCamera())
    check(visible(arr) == 0 and not messages.errors, "empty leaves only: drew %.3f, errors %s"
          % (visible(arr), messages.errors))


def case_caching():
    data = wavelet()
    leaves = split_2x2x1(data)
    prop = scalar_property(37, 277, opacity=0.3)
    mb = multiblock(leaves)
    arr, w2i, m, ren, rw = render(mb, prop)
    check(m.GetNumberOfOctreeBuilds() == 4 and m.GetLastRaysCast() > 0, "first frame: builds %d"
          % m.GetNumberOfOctreeBuilds())
    rw.Render()  # the first frames settle the camera's clipping range (a single image's too)
    rw.Render()
    check(m.GetLastFrameWasCached() and m.GetLastRaysCast() == 0,
          "unchanged frame is redrawn from the cache")
    ren.GetActiveCamera().Azimuth(5)
    rw.Render()
    check(not m.GetLastFrameWasCached() and m.GetNumberOfOctreeBuilds() == 4,
          "camera change casts again without rebuilding")
    # One leaf's data changes: that leaf's octree alone is rebuilt. (Its interior: the leaves
    # render ghosted copies for the adaptive steps, and a neighbour whose ghost layers change is
    # rebuilt too.)
    scalars = leaves[1].GetPointData().GetScalars()
    le = leaves[1].GetExtent()
    view = vtk_to_numpy(scalars).reshape(le[5] - le[4] + 1, le[3] - le[2] + 1, le[1] - le[0] + 1)
    view[:, :-2, 2:] *= 0.9
    scalars.Modified()
    edited, _ = capture(rw)
    check(m.GetNumberOfOctreeBuilds() == 5, "one leaf changed: builds %d, 5 expected"
          % m.GetNumberOfOctreeBuilds())
    check(rmse(edited, arr) > 0.5, "the edited leaf does not show")
    # Zero opacity moves: every leaf re-derives, none rebuilds.
    prop.GetScalarOpacity().AddPoint(80, 0.2)
    rw.Render()
    check(m.GetNumberOfOctreeBuilds() == 5 and m.GetNumberOfOctreeReclassifications() == 4,
          "transfer-function change: builds %d, re-derivations %d (5, 4 expected)"
          % (m.GetNumberOfOctreeBuilds(), m.GetNumberOfOctreeReclassifications()))
    # The leaves' mappers follow this mapper's settings: what a fresh mapper draws with them.
    before, _ = capture(rw)
    m.SetSampleDistance(0.25)
    now, _ = capture(rw)
    fine = render(mb, prop, ren.GetActiveCamera(), lambda mm: mm.SetSampleDistance(0.25))[0]
    check(np.array_equal(now, fine), "sample distance 0.25: differs from a fresh mapper's (RMSE "
          "%.3f)" % rmse(now, fine))
    check(not np.array_equal(now, before), "sample distance 0.25: the picture did not change")
    # Shading: the leaves' ghosted copies are made once and kept while nothing changes.
    prop.ShadeOn()
    rw.Render()
    builds = m.GetNumberOfOctreeBuilds()
    rw.Render()
    ren.GetActiveCamera().Azimuth(5)
    rw.Render()
    rw.Render()
    check(m.GetLastFrameWasCached() and m.GetNumberOfOctreeBuilds() == builds,
          "shaded: unchanged frame cached (%s), octrees kept (builds %d, then %d)"
          % (m.GetLastFrameWasCached(), builds, m.GetNumberOfOctreeBuilds()))


def case_split_intensity():
    """Maximum and minimum intensity projection of the split volume: the leaves combine by their
    extremes (the unsplit volume's picture), not by blending their projections. The opacity
    functions are zero at the extreme end of the range, so a leaf's own visible extreme is often
    not the ray's."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    data = wavelet()
    mb = multiblock(split_2x2x1(data))
    for name, points in (("max", ((37, 0), (150, 0.1), (215, 0.9), (277, 0))),
                         ("min", ((37, 0), (70, 0.9), (140, 0.3), (277, 0)))):
        prop = scalar_property(37, 277, opacity=0.3)
        otf = vtkPiecewiseFunction()
        for x, y in points:
            otf.AddPoint(x, y)
        prop.SetScalarOpacity(otf)

        def conf(m, name=name):
            if name == "max":
                m.SetBlendModeToMaximumIntensity()
            else:
                m.SetBlendModeToMinimumIntensity()
        ref, w2i, _, ren0, _ = render(data, prop, configure=conf)
        arr, w2i_mb, m, _, _ = render(mb, prop, ren0.GetActiveCamera(), conf)
        save("multiblock_unsplit_" + name, w2i)
        save("multiblock_split_" + name, w2i_mb)
        check(visible(ref) > 0.2, name + ": unsplit volume not visible")
        check(m.GetLastNumberOfLeaves() == 4, "%s: %d leaves rendered, 4 expected"
              % (name, m.GetLastNumberOfLeaves()))
        # Measured identical (main, which blended the leaves' projections: 16.6/255 and 9.5/255).
        compare(name, arr, ref, 0.05, 1, 0.0)


def split_x(data):
    """Two blocks of `data` cut at the middle of x (not on an 8^3 block face), sharing a point
    layer."""
    e = data.GetExtent()
    mx = (e[0] + e[1]) // 2
    return [sub_image(data, (e[0], mx) + tuple(e[2:])), sub_image(data, (mx, e[1]) + tuple(e[2:]))]


def steps_property(scene, shade):
    """The sharp scene: an opacity peak 180-185-190 over the wavelet's 37-277 (the whole takes
    shortened steps there); the dense one: a gentle ramp 0 -> 0.05 over the whole range, flat
    enough for lengthened steps."""
    from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
    prop = scalar_property(37, 277, opacity=0.3, shade=shade)
    otf = vtkPiecewiseFunction()
    points = ((37, 0), (180, 0), (185, 1), (190, 0), (277, 0)) if scene == "sharp" else \
        ((37, 0), (277, 0.05))
    for x, y in points:
        otf.AddPoint(x, y)
    prop.SetScalarOpacity(otf)
    return prop


# Leaves with the whole's adaptive steps, against the whole image. Octree off, back to front (no
# early termination): exactly the whole's samples (measured: every scene and split). Front to back
# each leaf stops on its own opacity, so the leaves take more samples than the whole where a ray's
# front leaf is opaque (measured +2.1 to +2.9 % on the sharp scene; bound 5 %). With the octree
# (default) each leaf skips the empty space of its own octree, whose cells are not the whole's:
# measured +5.8 % (unlit) and +12.6 % (shaded) of the whole's samples on the sharp scene, 2x2x1
# (bound -20 to +20 %), images unchanged. Fixed steps on the leaves (main before this): 0.29 to
# 0.35x (sharp) or 1.79 to 1.83x (dense) the whole's samples, up to 11/255 RMSE.
STEPS_RMSE, STEPS_MAX = 0.1, 2
STEPS_RUNS = ((1, False, 0.0, 0.0), (0, False, 0.0, 0.05), (0, True, -0.2, 0.2))


def case_adaptive_steps():
    """The leaves of a split volume take the whole's adaptive (shortened and lengthened) steps:
    the same image and the same samples as the uncut volume, unlit and shaded, 2 and 2x2x1
    leaves, a multiblock and a partitioned dataset; the figures are made once, not per frame."""
    data = wavelet()
    splits = {"2": split_x(data), "2x2x1": split_2x2x1(data)}
    for scene in ("sharp", "dense"):
        for shade in (False, True):
            prop = steps_property(scene, shade)
            for mode, octree, below, above in STEPS_RUNS:
                mode_name = ("front_to_back", "back_to_front")[mode] + ("_octree" if octree else "")

                def conf(m, mode=mode, octree=octree):
                    m.SetCompositingMode(mode)
                    m.SetUseOctree(octree)

                def conf_fixed(m, mode=mode):
                    conf(m)
                    m.SetAdaptiveSteps(False)
                ref, w2i, m0, ren0, _ = render(data, prop, configure=conf)
                whole = m0.GetLastSamples()
                tag = scene + ("_shaded" if shade else "")
                label0 = tag + " " + mode_name
                check(visible(ref) > 0.1, label0 + ": whole not visible")
                fixed = -1
                if mode == 1 and not octree:
                    save("multiblock_steps_whole_" + tag, w2i)
                    fixed = render(data, prop, ren0.GetActiveCamera(),
                                   conf_fixed)[2].GetLastSamples()
                    print("%s: whole %d samples adaptive, %d fixed (%.2fx)"
                          % (label0, whole, fixed, whole / max(fixed, 1)))
                    # The scene must need adaptive steps, else the test shows nothing.
                    check(abs(whole - fixed) > 0.25 * fixed, "%s: adaptive steps change the "
                          "samples by less than 25%% (%d against %d)" % (label0, whole, fixed))
                for split, leaves in splits.items():
                    if mode == 0 and split != "2x2x1":
                        continue  # (time) front to back: 2x2x1 only
                    kinds = [("multiblock", multiblock(leaves))]
                    if split == "2x2x1" and not shade and mode == 1 and not octree:
                        pds = vtkPartitionedDataSet()
                        for i, leaf in enumerate(leaves):
                            pds.SetPartition(i, leaf)
                        kinds.append(("partitioned", pds))
                    for kind, composite in kinds:
                        label = "%s %s %s" % (label0, split, kind)
                        arr, w2i_mb, m, _, _ = render(composite, prop, ren0.GetActiveCamera(),
                                                      conf)
                        if kind == "multiblock" and mode == 1 and not octree:
                            save("multiblock_steps_%s_%s" % (split, tag), w2i_mb)
                        samples = m.GetLastSamples()
                        check(m.GetLastNumberOfLeaves() == len(leaves), "%s: %d leaves drawn"
                              % (label, m.GetLastNumberOfLeaves()))
                        print("%s: %d samples (%.4fx the whole's)"
                              % (label, samples, samples / max(whole, 1)))
                        compare(label, arr, ref, STEPS_RMSE, STEPS_MAX, 0.0)
                        check((1 + below) * whole <= samples <= (1 + above) * whole,
                              "%s: %d samples, the "
                              "whole takes %d (fixed steps %d)" % (label, samples, whole, fixed))
    # The figures are made once per change of the data, not per frame.
    leaves = split_2x2x1(data)
    prop = steps_property("sharp", False)
    back = lambda mm: (mm.SetCompositingMode(1), mm.SetUseOctree(False))  # noqa: E731
    arr, _, m, ren, rw = render(multiblock(leaves), prop, configure=back)
    def computations():  # -1 on a build without the count (main before this change)
        return m.GetNumberOfLeafStepComputations() if hasattr(
            m, "GetNumberOfLeafStepComputations") else -1
    count = computations()
    check(count == 1, "first frame: the figures computed %d times, once expected" % count)
    for _ in range(3):
        ren.GetActiveCamera().Azimuth(5)
        rw.Render()
    prop.GetScalarOpacity().AddPoint(200, 0.5)  # steps follow the function, figures stay
    rw.Render()
    check(computations() == 1 and not m.GetLastFrameWasCached(),
          "camera and transfer-function changes computed the figures again (%d)" % computations())
    # One leaf's interior changes (its shared faces stay the neighbours' values): the figures are
    # made again, and the leaves draw what the edited whole volume draws. The neighbours whose
    # ghost layers hold changed points rebuild their octrees (here all: each touches leaf 1).
    scalars = leaves[1].GetPointData().GetScalars()
    le = leaves[1].GetExtent()
    view = vtk_to_numpy(scalars).reshape(le[5] - le[4] + 1, le[3] - le[2] + 1, le[1] - le[0] + 1)
    view[:, :-1, 1:] *= 0.9
    scalars.Modified()
    builds = m.GetNumberOfOctreeBuilds()
    now, _ = capture(rw)
    check(m.GetNumberOfOctreeBuilds() == builds + 4, "edit next to every leaf: %d octree builds, "
          "4 expected" % (m.GetNumberOfOctreeBuilds() - builds))
    check(computations() == 2, "a leaf's data changed: figures computed %d times, 2 expected"
          % computations())
    edited = vtkImageData()
    edited.DeepCopy(data)
    e = data.GetExtent()
    values = vtk_to_numpy(edited.GetPointData().GetScalars()).reshape(
        e[5] - e[4] + 1, e[3] - e[2] + 1, e[1] - e[0] + 1)
    values[:, le[2] - e[2]:le[3] - e[2], le[0] - e[0] + 1:le[1] - e[0] + 1] *= 0.9
    ref, _, m1, _, _ = render(edited, prop, ren.GetActiveCamera(), back)
    compare("sharp 2x2x1 after an edit", now, ref, STEPS_RMSE, STEPS_MAX, 0.0)
    check(m.GetLastSamples() == m1.GetLastSamples(), "after an edit: %d samples, the whole %d"
          % (m.GetLastSamples(), m1.GetLastSamples()))
    # AdaptiveSteps off: the leaves take the whole's fixed steps, but for the steps across shared
    # faces, which unlit leaves without ghost layers take as two partial steps (measured +2.1 %).
    m.SetAdaptiveSteps(False)
    rw.Render()
    fixed_leaves = m.GetLastSamples()
    fixed_whole = render(edited, prop, ren.GetActiveCamera(),
                         lambda mm: (back(mm), mm.SetAdaptiveSteps(False)))[2].GetLastSamples()
    print("AdaptiveSteps off: leaves %d samples, whole %d" % (fixed_leaves, fixed_whole))
    check(fixed_whole <= fixed_leaves <= 1.03 * fixed_whole,
          "AdaptiveSteps off: leaves %d samples, whole %d" % (fixed_leaves, fixed_whole))
    # LeafAdaptiveSteps off (as the ParaView representation sets it): AdaptiveSteps on, yet the
    # leaves keep the fixed steps, and their figures are not made.
    m.SetAdaptiveSteps(True)
    m.SetLeafAdaptiveSteps(False)
    before = computations()
    rw.Render()
    print("LeafAdaptiveSteps off: leaves %d samples (fixed %d)" % (m.GetLastSamples(), fixed_leaves))
    check(m.GetLastSamples() == fixed_leaves and computations() == before,
          "LeafAdaptiveSteps off: %d samples, %d with fixed steps; figures %d -> %d"
          % (m.GetLastSamples(), fixed_leaves, before, computations()))


CASES = {
    "adaptive_steps": case_adaptive_steps,
    "split": case_split,
    "split_intensity": case_split_intensity,
    "gap_empty_nonimage": case_gap_empty_nonimage,
    "caching": case_caching,
}

os.makedirs(args.out, exist_ok=True)
CASES[args.case]()
finish()
