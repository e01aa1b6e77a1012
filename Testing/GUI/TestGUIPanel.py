"""Set-up for TestGUIPanel: paraview --dr --script=TestGUIPanel.py --test-script=TestGUIPanel.xml --exit.

Loads the plugin (path in OCTREEVOLUME_PLUGIN) into the GUI; the recorded events in
TestGUIPanel.xml then create a Wavelet from the Sources menu, switch its representation in the
Properties panel and check which property widgets are visible.
"""
import os

from paraview.simple import LoadPlugin

LoadPlugin(os.environ["OCTREEVOLUME_PLUGIN"], remote=False, ns=globals())
