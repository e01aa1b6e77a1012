"""Replication groups under pvbatch --symmetric: renders a skewed scene and gathers work counters.

Usage: mpirun -np N pvbatch --symmetric TestReplicationGroupsRender.py <plugin.so> <out dir> <tag>
       <ReplicationGroupSize> [skew|even]
The scene: a wavelet whose visible content sits in one octant (one eighth of the volume), in
First Hit mode with an opaque sphere cutting into it ("even": the content fills the whole volume). For each mode (Front To Back, First Hit) and camera (perspective,
parallel) writes <out>/<tag>_<mode>_<camera>.png, and <out>/<tag>_work.json with each rank's
layout (groups, group, members), rays, samples and voxel memory from its last frame.
TestReplicationGroupsCompare.py compares the images with the 1-rank ones.
Any failure exits non-zero at once (an uncaught exception would hang the MPI job).
"""
import json
import os
import sys
import traceback

try:
    from paraview.simple import *  # noqa: F401,F403
    from vtkmodules.vtkParallelCore import vtkMultiProcessController
    from vtkmodules.vtkCommonCore import vtkDoubleArray

    plugin, out, tag, group_size = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    scene = sys.argv[5] if len(sys.argv) > 5 else "skew"
    controller = vtkMultiProcessController.GetGlobalController()
    rank = controller.GetLocalProcessId() if controller else 0
    ranks = controller.GetNumberOfProcesses() if controller else 1
    if rank == 0:
        os.makedirs(out, exist_ok=True)
    LoadPlugin(plugin, remote=False, ns=globals())
    # The plugin's wrapped classes, so the representation shows its own methods.
    sys.path.insert(0, os.path.join(os.path.dirname(plugin), "python"))
    import octreevolume.OctreeVolumeRendering  # noqa: F401
    import octreevolume.OctreeVolumeRenderingParaView  # noqa: F401

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Python"))
    import ovtest

    wavelet = Wavelet()
    wavelet.WholeExtent = [-24, 24, -20, 20, -16, 16]
    skew = Calculator(Input=wavelet)
    skew.ResultArrayName = "skew"
    skew.Function = "RTData*(coordsX>0)*(coordsY>0)*(coordsZ>0)" if scene == "skew" else "RTData"

    v = ovtest.new_view(300)
    d = Show(skew, v)
    d.SetRepresentationType("Octree Volume")
    ColorBy(d, ("POINTS", "skew"))
    lut = GetColorTransferFunction("skew")
    lut.RescaleTransferFunction(37.0, 277.0)
    otf = GetOpacityTransferFunction("skew")
    d.ReplicationGroupSize = group_size
    d.EarlyTerminationOpacity = 0.999
    # The opaque sphere is shown in First Hit mode only: with ordered compositing ParaView 5.11
    # fails to redistribute it to the ranks ("Error parsing XML in stream" on some ranks, parts
    # of the sphere missing; the same with its own "Volume" representation).
    sphere = Sphere(Radius=9, Center=[12, 10, 8], ThetaResolution=40, PhiResolution=40)
    sd = Show(sphere, v)
    sd.DiffuseColor = [0.9, 0.9, 0.9]
    sd.ColorArrayName = ["POINTS", ""]

    rep = d.GetClientSideObject().GetActiveRepresentation()
    if rep.GetClassName() != "vtkOctreeVolumeRepresentation":
        raise RuntimeError("active representation is " + rep.GetClassName())

    work = []
    for mode in ("Front To Back", "First Hit"):
        d.CompositingMode = mode
        sd.Visibility = 1 if mode == "First Hit" else 0
        if mode == "First Hit":
            otf.Points = [0, 0, 0.5, 0, 150, 0, 0.5, 0, 151, 1, 0.5, 0, 277, 1, 0.5, 0]
            d.FirstHitOpacityThreshold = 0.2
        else:
            otf.Points = [0, 0, 0.5, 0, 37, 0, 0.5, 0, 277, 0.5, 0.5, 0]
        for camera in ("perspective", "parallel"):
            v.CameraParallelProjection = 1 if camera == "parallel" else 0
            ovtest.frame(v, 35, 25)
            Render(v)
            SaveScreenshot(os.path.join(out, "%s_%s_%s.png" % (tag, mode.replace(" ", ""), camera)),
                           v)
            mapper = rep.GetOctreeMapper()
            piece = mapper.GetInput()
            local = vtkDoubleArray()
            for value in (rank, rep.GetNumberOfGroups(), rep.GetGroup(), rep.GetGroupMembers(),
                          rep.GetGroupMember(), mapper.GetLastRaysCast(), mapper.GetLastSamples(),
                          piece.GetNumberOfPoints() if piece else 0,
                          piece.GetActualMemorySize() if piece else 0):
                local.InsertNextValue(float(value))
            gathered = vtkDoubleArray()
            if os.environ.get("OV_NO_GATHER"):
                gathered.DeepCopy(local)
                ranks = 1
            elif ranks > 1:
                controller.Gather(local, gathered, 0)
            else:
                gathered.DeepCopy(local)
            if rank == 0:
                rows = [[gathered.GetValue(9 * r + i) for i in range(9)] for r in range(ranks)]
                work.append({"mode": mode, "camera": camera, "ranks": [
                    {"rank": int(x[0]), "groups": int(x[1]), "group": int(x[2]),
                     "members": int(x[3]), "member": int(x[4]), "rays": int(x[5]),
                     "samples": int(x[6]), "points": int(x[7]), "memory_kib": int(x[8])}
                    for x in rows]})
    if rank == 0:
        with open(os.path.join(out, "%s_work.json" % tag), "w") as f:
            json.dump({"ranks": ranks, "replication_group_size": group_size, "frames": work}, f,
                      indent=1)
    print("rendered", tag, "rank", rank)
except Exception:
    os.write(2, traceback.format_exc().encode())
    os._exit(1)
