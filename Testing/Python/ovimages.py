"""Helpers shared by the pvpython tests: read, measure and compare PNGs; standard views."""
import math
import os
import shutil
import sys

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader


failures = []


def check(condition, message):
    """Records (and prints) a failed check; finish() then fails the test script."""
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def finish(exit=sys.exit):
    """Ends a test script: status 1 if any check failed (exit: sys.exit, or os._exit)."""
    if failures:
        print("%d check(s) failed" % len(failures))
        sys.stdout.flush()
        exit(1)
    print("ok")
    sys.stdout.flush()


def read_png(path):
    r = vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    d = img.GetDimensions()
    return vtk_to_numpy(img.GetPointData().GetScalars()).reshape(d[1], d[0], -1)[:, :, :3].astype(int)


def visible(arr, background=(25, 25, 38), level=8):
    """Share of the pixels that differ from the background by more than `level`."""
    return float(np.mean(np.abs(arr - np.array(background)).max(axis=2) > level))


def rmse(a, b):
    return math.sqrt(float(np.mean((a.astype(float) - b.astype(float)) ** 2)))


def compare_baseline(png, baseline, update=False, max_rmse=1.0, max_bad=0.002):
    """Compares `png` with `baseline`; returns an error message or None. `update` copies."""
    if update:
        shutil.copyfile(png, baseline)
        print("baseline written:", baseline)
        return None
    if not os.path.exists(baseline):
        return "missing baseline " + baseline
    a, b = read_png(png), read_png(baseline)
    if a.shape != b.shape:
        return "%s: size %s, baseline %s" % (png, a.shape, b.shape)
    diff = np.abs(a - b)
    e = rmse(a, b)
    bad = float(np.mean(diff.max(axis=2) > 16))
    print("%s: RMSE %.3f, pixels off by >16: %.4f%%" % (os.path.basename(png), e, 100 * bad))
    if e > max_rmse or bad > max_bad:
        return "%s differs from its baseline (RMSE %.3f, bad %.4f)" % (png, e, bad)
    return None


def new_view(size=260):
    """A paraview.simple render view with a fixed background, no FXAA, no orientation axes;
    size: the edge of a square view, or [width, height]."""
    from paraview.simple import CreateRenderView
    v = CreateRenderView()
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
    from paraview.simple import GetActiveCamera
    v.ResetCamera()
    cam = GetActiveCamera()
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    v.ResetCamera()
