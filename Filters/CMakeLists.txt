# Processed by vtk_module_build() (through paraview_add_plugin()).
#
# No filters yet. HEADER_ONLY lets the module exist without sources (an INTERFACE target), so the
# plugin and its module list need no change when the first filter arrives: list it under CLASSES
# and drop HEADER_ONLY.
vtk_module_add_module(OctreeVolume::Filters
  HEADER_ONLY)
