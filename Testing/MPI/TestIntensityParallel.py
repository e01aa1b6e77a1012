"""Maximum and minimum intensity projection, and the 2-D transfer function, of "Octree Volume"
under pvbatch on N ranks.

Usage: mpirun -np N pvbatch TestIntensityParallel.py <plugin.so> <out dir> <tag>
Writes <out>/<tag>_<scene>.png and <out>/<tag>_frames.json (per scene: whether the frame was
composited exactly); TestIntensityParallelCompare.py compares the rank counts. The scenes: a
wavelet's maximum and minimum projections whose opacity functions are zero at the extreme end of
the range (so a piece's own extreme says nothing about the whole ray's), the maximum with an
opaque sphere cutting into the volume, the maximum of cell data, and the maximum with
replication groups of 2 ranks; then the maximum with ExactParallelCompositing off, which IceT
blends (the one frame allowed to depend on the rank count); then a 2-D transfer function over
the scalar and its gradient magnitude, and over the scalar and a second point array (a
Calculator's, computed per piece), whose axes must span the whole data's ranges on every rank;
then shortened steps (AdaptiveSteps) on a sharp opacity peak, unlit and shaded, and the same with
fixed steps; then lengthened steps on a dense field (a gentle opacity ramp over the whole range),
and the same with fixed steps. The blend modes are set past the property's domain, as ParaView
5.11 offers only Composite, Isosurface and Slice in its panel.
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

    messages = ovtest.Messages()
    wavelet = Wavelet()
    wavelet.WholeExtent = [-24, 24, -20, 20, -16, 16]
    cells = PointDatatoCellData(Input=wavelet)
    v = ovtest.new_view([220, 170])
    sphere = Sphere(Radius=8, Center=[10, 6, 6], ThetaResolution=32, PhiResolution=32)
    sd = Show(sphere, v)
    sd.DiffuseColor = [0.9, 0.9, 0.9]
    sd.ColorArrayName = ["POINTS", ""]
    Hide(sphere, v)

    def show(source, association):
        d = Show(source, v)
        d.SetRepresentationType("Octree Volume")
        ColorBy(d, (association, "RTData"))
        GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
        return d

    d = show(wavelet, "POINTS")
    dc = show(cells, "CELLS")
    Hide(cells, v)
    otf = GetOpacityTransferFunction("RTData")
    # Maximum: the top of the range is transparent, the upper middle opaque.
    max_points = [37, 0, 0.5, 0, 150, 0.1, 0.5, 0, 215, 0.9, 0.5, 0, 277, 0, 0.5, 0]
    # Minimum: the bottom of the range is transparent, the lower middle opaque.
    min_points = [37, 0, 0.5, 0, 70, 0.9, 0.5, 0, 140, 0.3, 0.5, 0, 277, 0, 0.5, 0]
    # (scene, display, blend mode: 1 maximum, 2 minimum, opacity points, sphere, group size)
    scenes = [("max", d, 1, max_points, False, 0),
              ("min", d, 2, min_points, False, 0),
              ("max_sphere", d, 1, max_points, True, 0),
              ("max_cells", dc, 1, max_points, False, 0),
              ("min_groups", d, 2, min_points, False, 2),
              # Left to IceT (which blends the ranks' projections): warned about, and the test's
              # comparison must see the difference.
              ("max_blended", d, 1, max_points, False, 0)]
    frames = {}
    for name, disp, blend, points, with_sphere, group in scenes:
        for other in (d, dc):
            other.Visibility = 1 if other is disp else 0
        sd.Visibility = 1 if with_sphere else 0
        disp.ReplicationGroupSize = group
        disp.ExactParallelCompositing = 0 if name == "max_blended" else 1
        otf.Points = points
        disp.GetProperty("BlendMode").SetElement(0, blend)
        disp.UpdateVTKObjects()
        ovtest.frame(v, 35, 25)
        Render(v)
        path = os.path.join(out, "%s_%s.png" % (tag, name))
        SaveScreenshot(path, v)
        rep = disp.GetClientSideObject().GetActiveRepresentation()
        compositor = rep.GetCompositor()
        frames[name] = {"exact": bool(compositor.GetLastFrameExact()),
                        "reason": compositor.GetLastFallbackReason(),
                        "members": rep.GetGroupMembers(),
                        "received_kib": compositor.GetLastBytesReceived() / 1024.0,
                        "exchange_ms": 1000 * compositor.GetLastExchangeTime()}
        print("%s %s: %.1f %% visible, %s" % (tag, name, 100 * ovtest.visible(
            ovtest.read_png(path)), frames[name]))
    # The 2-D transfer function (RTData x its gradient magnitude, RTData x a second array): the
    # table's axes span the whole data's ranges on every rank (each piece's own ranges would
    # stretch the table differently per piece).
    other = Calculator(Input=wavelet, ResultArrayName="other", Function="coordsX + 0.5*coordsZ")
    do = show(other, "POINTS")
    lo, hi = 37.0, 277.0  # RTData's range on this extent, rounded outwards
    for name, by_gradient in (("tf2d_gradient", True), ("tf2d_array", False)):
        for other_display in (d, dc, do):
            other_display.Visibility = 1 if other_display is do else 0
        sd.Visibility = 0
        do.GetProperty("BlendMode").SetElement(0, 0)
        do.UseTransfer2D = 1
        do.UseGradientForTransfer2D = 1 if by_gradient else 0
        if not by_gradient:
            do.ColorArray2Name = ["POINTS", "other"]
            # Another colour array and back, with the 2-D function on: the table's x axis
            # follows (the representation gathers the chosen array's range again).
            ColorBy(do, ("POINTS", "other"))
            Render(v)
            ColorBy(do, ("POINTS", "RTData"))
        tf2d = do.TransferFunction2D or GetTransferFunction2D("RTData")
        if by_gradient:
            ymax = 0.25 * (hi - lo)
            tf2d.Range = [lo, hi, 0.0, ymax]
            tf2d.Boxes = [140, 0.15 * ymax, hi - 140, 0.85 * ymax, 1.0, 0.55, 0.1, 0.08,
                          190, 0.0, hi - 190, 0.15 * ymax, 0.2, 0.4, 1.0, 0.04]
        else:
            tf2d.Range = [lo, hi, -32.0, 32.0]
            tf2d.Boxes = [120, 0.0, hi - 120, 32.0, 1.0, 0.5, 0.2, 0.12,
                          120, -32.0, hi - 120, 32.0, 0.2, 0.6, 1.0, 0.05]
        tf2d.OutputDimensions = [64, 64]
        do.TransferFunction2D = tf2d
        do.UpdateVTKObjects()
        ovtest.frame(v, 35, 25)
        Render(v)
        path = os.path.join(out, "%s_%s.png" % (tag, name))
        SaveScreenshot(path, v)
        compositor = do.GetClientSideObject().GetActiveRepresentation().GetCompositor()
        frames[name] = {"exact": bool(compositor.GetLastFrameExact()),
                        "reason": compositor.GetLastFallbackReason(),
                        "members": 1,
                        "x_range": list(do.GetClientSideObject().GetActiveRepresentation()
                                        .GetOctreeMapper().GetTransfer2DXRange()),
                        "received_kib": compositor.GetLastBytesReceived() / 1024.0,
                        "exchange_ms": 1000 * compositor.GetLastExchangeTime()}
        print("%s %s: %.1f %% visible, %s" % (tag, name, 100 * ovtest.visible(
            ovtest.read_png(path)), frames[name]))
    # Shortened steps (AdaptiveSteps, point sampling): a sharp opacity peak, unlit and shaded,
    # on the whole's grid on every rank count (the ranks' step figures joined by an all-reduce,
    # vtkOctreeVolumeRepresentation::GatherPieceSteps), and the same with fixed steps, which the
    # comparison must find far from the shortened image. Rank 0's mapper reports its samples and
    # whether it took the joined figures.
    for other_display in (dc, do):
        other_display.Visibility = 0
    d.Visibility = 1
    d.GetProperty("BlendMode").SetElement(0, 0)
    d.ReplicationGroupSize = 1
    d.ExactParallelCompositing = 1
    peak = [37, 0, 0.5, 0, 180, 0, 0.5, 0, 185, 1, 0.5, 0, 190, 0, 0.5, 0, 277, 0, 0.5, 0]
    # Lengthened steps: a dense field (a gentle ramp over the whole range), where every block's
    # steps may be 2 or 4 nominal ones.
    dense = [37, 0, 0.5, 0, 277, 0.05, 0.5, 0]
    # One camera for all (ovtest.frame turns the camera from where it is), so that the adaptive
    # and the fixed images differ by their steps only.
    ovtest.frame(v, 35, 25)
    for name, adaptive, shade, points in (
            ("steps", 1, 0, peak), ("steps_fixed", 0, 0, peak), ("steps_shaded", 1, 1, peak),
            ("steps_shaded_fixed", 0, 1, peak), ("steps_dense", 1, 0, dense),
            ("steps_dense_fixed", 0, 0, dense)):
        otf.Points = points
        d.AdaptiveSteps = adaptive
        d.Shade = shade
        d.UpdateVTKObjects()
        Render(v)
        path = os.path.join(out, "%s_%s.png" % (tag, name))
        SaveScreenshot(path, v)
        rep = d.GetClientSideObject().GetActiveRepresentation()
        compositor = rep.GetCompositor()
        mapper = rep.GetOctreeMapper()
        frames[name] = {"exact": bool(compositor.GetLastFrameExact()),
                        "reason": compositor.GetLastFallbackReason(),
                        "members": rep.GetGroupMembers(),
                        "samples": mapper.GetLastSamples(),
                        "piece_steps": bool(mapper.GetLastUsedPieceSteps()),
                        "received_kib": compositor.GetLastBytesReceived() / 1024.0,
                        "exchange_ms": 1000 * compositor.GetLastExchangeTime()}
        print("%s %s: %.1f %% visible, %s" % (tag, name, 100 * ovtest.visible(
            ovtest.read_png(path)), frames[name]))
    frames["gl_errors"] = messages.gl_errors()
    frames["warnings"] = messages.warnings
    with open(os.path.join(out, tag + "_frames.json"), "w") as f:
        json.dump(frames, f, indent=1)
    sys.stdout.flush()
except Exception:
    traceback.print_exc()
    sys.stdout.flush()
    os._exit(1)
