# Processed by vtk_module_build() (through paraview_add_plugin()).
vtk_module_add_module(OctreeVolume::RenderingParaView
  CLASSES
    vtkOctreeVolumeCompositor
    vtkOctreeVolumeReplicationLayout
    vtkOctreeVolumeRepresentation)
# The kernel, for its per-pixel ordered compositing (ovLayers.h, vtkOctreeVolumeCompositor);
# PRIVATE for the reason Rendering/Mapper/CMakeLists.txt gives.
vtk_module_link(OctreeVolume::RenderingParaView
  PRIVATE
    OctreeVolumeCore)
