# Processed by vtk_module_build() (through paraview_add_plugin()).
vtk_module_add_module(OctreeVolume::RenderingParaView
  CLASSES
    vtkOctreeVolumeReplicationLayout
    vtkOctreeVolumeRepresentation)
