"""Shortened steps in ParaView: "Octree Volume" samples on the whole dataset's grid
(SampleGridBounds), whose shortened steps come from step figures the representation gathers
(vtkOctreeVolumeRepresentation::GatherPieceSteps; one rank here). A wavelet with a sharp opacity
peak, unlit and shaded: AdaptiveSteps on must take more samples than off and draw the image the
plain vtkOctreeVolumeMapper draws with its own shortened steps (same data, property and camera),
while fixed steps differ from it. Then a gentle opacity ramp over the whole range (a dense field):
AdaptiveSteps on must take the lengthened steps, far fewer samples than off and about as many as
the plain mapper's, and draw the plain mapper's image.

Usage: pvpython TestShortenedStepsRepresentation.py <plugin.so> <out dir>
"""
import os
import sys
import traceback

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
import ovtest  # noqa: E402
from ovtest import check, finish  # noqa: E402

SIZE = 300
# Measured (one rank, 300^2, RMSE in 8-bit units): shortened vs plain mapper 0.12 unlit, 0.005
# shaded (bound 1: the same steps must give the same image), fixed vs plain mapper 8.6 and 9.6
# (the sharp peak's aliasing that the shortened steps remove); samples 3.55x the fixed steps'.
MAX_SAME = 1.0
MIN_FIXED = 3.0
# Dense field, measured (one rank, 300^2): lengthened steps 0.44x the fixed steps' samples, the
# plain mapper's count exactly (830142), RMSE 0.000 against its image (fixed steps 0.202); before
# pieces took lengthened steps, 1.00x.
MAX_DENSE_SHARE = 0.7

try:
    from paraview.simple import *  # noqa: F401,F403
    from paraview import servermanager
    from vtkmodules.vtkRenderingCore import vtkLight, vtkVolumeProperty
    plugin, out = sys.argv[1:3]
    os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())
    sys.path.insert(0, os.path.join(os.path.dirname(plugin), "python"))
    from octreevolume.OctreeVolumeRendering import vtkOctreeVolumeMapper
    import octreevolume.OctreeVolumeRenderingParaView  # noqa: F401
    messages = ovtest.Messages()

    w = Wavelet()
    w.WholeExtent = [-32, 32, -32, 32, -32, 32]
    v = ovtest.new_view(SIZE)
    d = Show(w, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 180, 0, 0.5, 0, 185, 1, 0.5,
                                                   0, 190, 0, 0.5, 0, 277, 0, 0.5, 0]
    ovtest.frame(v)
    Render(v)
    rep = d.GetClientSideObject().GetActiveRepresentation()
    mapper = rep.GetOctreeMapper()
    image = servermanager.Fetch(w)

    def plain(prop, adaptive, tag="plain"):
        """The plain mapper's image of the same data, property and camera (RGB array)."""
        ren, rw = ovtest.render_window(SIZE, background=(0.1, 0.1, 0.15))
        m = vtkOctreeVolumeMapper()
        m.SetAdaptiveSteps(adaptive)
        m.SetSampleDistance(mapper.GetSampleDistance())
        m.SetEarlyTerminationOpacity(mapper.GetEarlyTerminationOpacity())
        m.SetCompositingMode(mapper.GetCompositingMode())
        m.SetScalarModeToUsePointFieldData()
        m.SelectScalarArray("RTData")
        p = vtkVolumeProperty()
        p.DeepCopy(prop)
        ren.AddVolume(ovtest.volume_of(image, p, m))
        ren.GetActiveCamera().DeepCopy(v.GetClientSideObject().GetActiveCamera())
        ren.ResetCameraClippingRange()
        # The view's lights (its light kit follows the camera), for the shaded comparison.
        lights = v.GetClientSideObject().GetRenderer().GetLights()
        lights.InitTraversal()
        for _ in range(lights.GetNumberOfItems()):
            light = vtkLight()
            light.DeepCopy(lights.GetNextItem())
            ren.AddLight(light)
        arr, w2i = ovtest.capture(rw)
        ovtest.save_png(w2i, os.path.join(out, "%s_%d.png" % (tag, adaptive)))
        return arr, m.GetLastSamples()

    for shade in (0, 1):
        d.Shade = shade
        shots, samples = {}, {}
        for adaptive in (0, 1, 0):
            d.AdaptiveSteps = adaptive
            Render(v)
            path = os.path.join(out, "shade%d_adaptive%d.png" % (shade, adaptive))
            SaveScreenshot(path, v)
            shots[adaptive] = ovtest.read_png(path)
            samples.setdefault(adaptive, []).append(mapper.GetLastSamples())
            check(bool(mapper.GetLastUsedPieceSteps()) == bool(adaptive),
                  "shade %d adaptive %d: piece steps used %d" %
                  (shade, adaptive, mapper.GetLastUsedPieceSteps()))
        share = ovtest.visible(shots[1])
        check(share > 0.1, "shade %d: nothing visible (%.3f)" % (shade, share))
        # Off again draws the fixed steps as before (the figures do not linger).
        check(samples[0][0] == samples[0][1],
              "shade %d: fixed steps changed: %s" % (shade, samples[0]))
        prop = rep.GetActor().GetProperty()
        ref, ref_samples = plain(prop, 1)
        e_short = ovtest.rmse(shots[1], ref)
        e_fixed = ovtest.rmse(shots[0], ref)
        print("shade %d: samples fixed %d, shortened %d (%.2fx), plain mapper %d; RMSE vs plain "
              "mapper: shortened %.3f, fixed %.3f" % (shade, samples[0][0], samples[1][0],
                                                      samples[1][0] / max(samples[0][0], 1),
                                                      ref_samples, e_short, e_fixed))
        check(samples[1][0] > 1.1 * samples[0][0],
              "shade %d: AdaptiveSteps took %d samples, fixed %d: no shortened steps" %
              (shade, samples[1][0], samples[0][0]))
        check(e_short <= MAX_SAME,
              "shade %d: shortened steps differ from the plain mapper's (RMSE %.3f)" %
              (shade, e_short))
        check(e_fixed >= MIN_FIXED,
              "shade %d: fixed steps equal the shortened ones (RMSE %.3f): scene too smooth" %
              (shade, e_fixed))
    # Lengthened steps: the dense field, unlit.
    d.Shade = 0
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 277, 0.05, 0.5, 0]
    samples = {}
    for adaptive in (0, 1):
        d.AdaptiveSteps = adaptive
        Render(v)
        path = os.path.join(out, "dense_adaptive%d.png" % adaptive)
        SaveScreenshot(path, v)
        shots[adaptive] = ovtest.read_png(path)
        samples[adaptive] = mapper.GetLastSamples()
        check(bool(mapper.GetLastUsedPieceSteps()) == bool(adaptive),
              "dense adaptive %d: piece steps used %d" % (adaptive, mapper.GetLastUsedPieceSteps()))
    check(ovtest.visible(shots[1]) > 0.1, "dense: nothing visible")
    ref, ref_samples = plain(rep.GetActor().GetProperty(), 1, "plain_dense")
    e_long, e_fixed = ovtest.rmse(shots[1], ref), ovtest.rmse(shots[0], ref)
    share = samples[1] / max(samples[0], 1)
    print("dense: samples fixed %d, lengthened %d (%.2fx), plain mapper %d; RMSE vs plain mapper: "
          "lengthened %.3f, fixed %.3f" % (samples[0], samples[1], share, ref_samples, e_long,
                                           e_fixed))
    check(share <= MAX_DENSE_SHARE, "dense: AdaptiveSteps took %.2fx the fixed steps' samples: no "
          "lengthened steps" % share)
    check(abs(samples[1] - ref_samples) <= 0.05 * ref_samples,
          "dense: %d samples, the plain mapper %d" % (samples[1], ref_samples))
    check(e_long <= MAX_SAME, "dense: lengthened steps differ from the plain mapper's (RMSE %.3f)"
          % e_long)
    ovtest.close_views()
    check(not messages.gl_errors(), "OpenGL errors: %s" % messages.gl_errors())
    check(not messages.errors, "errors: %s" % messages.errors)
except Exception:
    traceback.print_exc()
    check(False, "exception")
finish()
