"""The cost of exact parallel compositing per frame, under pvbatch (not a test: no assertion).

Usage: mpirun -np N pvbatch BenchParallelCompositing.py <plugin.so> <out.json> [frames]
For image sizes 200x150, 400x300 and 800x600 renders `frames` still frames (default 5), the
camera turning a little every frame so that nothing is cached, with ExactParallelCompositing on
and off (IceT's 8-bit path), and records per frame the wall time of the render, and on the root
the compositor's exchange time (broadcasts, gather and per-pixel compositing), the time waited
for slower ranks, the casting time and the bytes received. Writes medians to <out.json>.
"""
import json
import os
import statistics
import sys
import time
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403

    plugin, out = sys.argv[1], sys.argv[2]
    frames = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    LoadPlugin(plugin, remote=False, ns=globals())
    sys.path.insert(0, os.path.join(os.path.dirname(plugin), "python"))
    import octreevolume.OctreeVolumeRenderingParaView  # noqa: F401

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest
    from vtkmodules.vtkParallelCore import vtkMultiProcessController

    ranks = vtkMultiProcessController.GetGlobalController().GetNumberOfProcesses()
    wavelet = Wavelet()
    wavelet.WholeExtent = [-40, 40, -35, 34, -28, 27]
    v = ovtest.new_view(200)
    d = Show(wavelet, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "RTData"))
    GetColorTransferFunction("RTData").RescaleTransferFunction(37.0, 277.0)
    GetOpacityTransferFunction("RTData").Points = [37, 0, 0.5, 0, 110, 0, 0.5, 0, 277, 0.35, 0.5,
                                                   0]
    c = d.GetClientSideObject().GetActiveRepresentation().GetCompositor()
    results = []
    for size in ([200, 150], [400, 300], [800, 600]):
        v.ViewSize = size
        for exact in (1, 0):
            d.ExactParallelCompositing = exact
            ovtest.frame(v, 35, 25)
            Render(v)  # the first frame builds the octree
            rows = []
            for _ in range(frames):
                GetActiveCamera().Azimuth(2)
                start = time.time()
                Render(v)
                rows.append((time.time() - start, c.GetLastExchangeTime(), c.GetLastWaitTime(),
                             c.GetLastCastTime(), c.GetLastBytesReceived()))
            med = [statistics.median(r[i] for r in rows) for i in range(5)]
            results.append({"ranks": ranks, "size": size, "exact": exact,
                            "frame_ms": 1e3 * med[0], "exchange_ms": 1e3 * med[1],
                            "wait_ms": 1e3 * med[2], "cast_ms": 1e3 * med[3],
                            "received_kib": med[4] / 1024})
            print(json.dumps(results[-1]), flush=True)
    with open(out, "w") as f:
        json.dump(results, f, indent=1)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
