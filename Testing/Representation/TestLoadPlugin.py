"""LoadPlugin() accepts the built plugin and ParaView reports it as loaded, under its name."""
import sys

from paraview.simple import LoadPlugin
from paraview.modules.vtkRemotingCore import vtkPVPluginTracker

path = sys.argv[1]
LoadPlugin(path, remote=False, ns=globals())
tracker = vtkPVPluginTracker.GetInstance()
loaded = [tracker.GetPluginName(i) for i in range(tracker.GetNumberOfPlugins())
          if tracker.GetPluginLoaded(i)]
if "OctreeVolume" not in loaded:
    print("OctreeVolume not among the loaded plugins:", loaded)
    sys.exit(1)
print("loaded:", path)
