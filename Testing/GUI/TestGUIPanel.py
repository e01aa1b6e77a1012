"""Set-up for TestGUIPanel: paraview --dr --script=TestGUIPanel.py --test-script=TestGUIPanel.xml --exit.

Loads the plugin (path in OCTREEVOLUME_PLUGIN) and shows a Wavelet as Outline in the GUI; the
XML test then switches the representation in the Properties panel and checks which property
widgets are visible.
"""
import os

from paraview.simple import *  # noqa: F401,F403

LoadPlugin(os.environ["OCTREEVOLUME_PLUGIN"], remote=False, ns=globals())
src = Wavelet()
SetActiveSource(src)
view = GetActiveViewOrCreate("RenderView")
display = Show(src, view)
display.SetRepresentationType("Outline")
Render(view)
