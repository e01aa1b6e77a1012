# Processed by vtk_module_build() (through paraview_add_plugin()).
set(classes
  vtkPackVoxelColors)

vtk_module_add_module(OctreeVolume::Filters
  CLASSES ${classes})
