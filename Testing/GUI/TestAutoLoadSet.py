"""Run inside the ParaView GUI: loads the plugin (OCTREEVOLUME_PLUGIN) and ticks its Auto Load
box the way Tools > Manage Plugins does (SetAutoLoadAndForce on the local plugins information
that the Plugin Manager dialog edits). ParaView then saves the plugin list with auto_load="1" in
its settings when it exits normally (--exit); test-autoload.sh checks the next start."""
import os

from paraview.simple import LoadPlugin
from paraview import servermanager

plugin = os.environ["OCTREEVOLUME_PLUGIN"]
LoadPlugin(plugin, remote=False)
info = servermanager.vtkSMProxyManager.GetProxyManager().GetPluginManager().GetLocalInformation()
names = [info.GetPluginName(i) for i in range(info.GetNumberOfPlugins())]
index = names.index("OctreeVolume")
info.SetAutoLoadAndForce(index, True)
print("auto load set for", info.GetPluginFileName(index))
