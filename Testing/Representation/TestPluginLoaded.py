"""Exits 0 if the OctreeVolume plugin is loaded without this script loading it (PV_PLUGIN_PATH
auto-load, or --plugins= on the GUI's command line). Works in pvpython and in paraview --script."""
import os

from paraview.modules.vtkRemotingCore import vtkPVPluginTracker

t = vtkPVPluginTracker.GetInstance()
loaded = [t.GetPluginName(i) for i in range(t.GetNumberOfPlugins()) if t.GetPluginLoaded(i)]
os.write(2, ("loaded plugins: %s\n" % loaded).encode())
os._exit(0 if "OctreeVolume" in loaded else 1)
